"""A real wheel ships assets/ and conf/ inside the package, and paths resolve there."""

import subprocess
import sys
import zipfile

import pytest

from tests.wheel import install_wheel


def test_wheel_contains_assets_and_conf(tmp_path):
    pytest.importorskip("hatchling")
    wheel, target = install_wheel(tmp_path)
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "cone_mj/assets/mjcf/khepera.xml" in names
    assert "cone_mj/assets/mjcf/arena.xml" in names
    assert any(n.startswith("cone_mj/conf/") for n in names)
    probe = (
        "import cone_mj.core.paths as p; from cone_mj.world.builder import build; "
        "from cone_mj.world.config import WorldConfig; build(WorldConfig()); print(p.mjcf('arena.xml'))"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe],
        cwd=tmp_path,
        check=True,
        capture_output=True,
        text=True,
        env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"},
    )
    assert out.stdout.strip().startswith(str(target))


def _pyproject() -> dict:
    import tomllib
    from pathlib import Path

    return tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())


def _name(requirement: str) -> str:
    import re

    return re.split(r"[<>=!~\[; ]", requirement, maxsplit=1)[0].lower().replace("_", "-")


def test_every_imported_package_is_declared():
    """Each third-party module cone_mj imports comes from a dependency (or an extra) of pyproject.toml."""
    import ast
    from importlib.metadata import packages_distributions
    from pathlib import Path

    project = _pyproject()["project"]
    declared = {_name(r) for r in project["dependencies"]}
    declared |= {_name(r) for extra in project["optional-dependencies"].values() for r in extra}
    modules = set()
    for f in (Path(__file__).resolve().parents[1] / "cone_mj").rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                modules |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                modules.add(node.module.split(".")[0])
    owners = packages_distributions()
    missing = sorted(
        m
        for m in modules - set(sys.stdlib_module_names) - {"cone_mj"}
        if not {_name(d) for d in owners.get(m, [m])} & declared
    )
    assert not missing, f"imported but not declared in pyproject.toml: {missing}"


def test_license_file_and_supported_python_range():
    from pathlib import Path

    from packaging.specifiers import SpecifierSet

    root = Path(__file__).resolve().parents[1]
    assert (root / "LICENSE").read_text().split()[:3] == ["Apache", "License", "Version"]
    assert _pyproject()["project"]["license"] == {"text": "Apache-2.0"}
    supported = SpecifierSet(_pyproject()["project"]["requires-python"])
    assert "3.11" in supported and "3.12" in supported and "3.13" not in supported
    assert ">=3.11,<3.13" in (root / "README.md").read_text()
