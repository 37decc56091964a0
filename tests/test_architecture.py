"""The layers of docs/architecture.md hold: each package imports only the packages below it (imports inside
functions included), evo/ is free of MuJoCo, and nothing imports Hydra's private API."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "cone_mj"
# package -> the cone_mj packages it may import (besides itself); the picture is in docs/architecture.md
LAYERS = {
    "core": set(),
    "evo": {"core"},
    "world": {"core"},
    "control": {"core", "world"},
    "tasks": {"core", "world"},
    "evaluate": {"core", "world", "control", "tasks"},
    "env": {"core", "world", "control", "tasks"},
    "analysis": {"core", "world", "control", "tasks", "evaluate", "env", "evo", "experiment"},
    "experiment": {"core", "world", "control", "tasks", "evaluate", "env", "evo", "analysis"},
}


def imports_of(path: Path) -> set[str]:
    """Every module a file imports, at any depth of the file."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
    return names


def package_files(package: str) -> list[Path]:
    return sorted((PKG / package).rglob("*.py"))


def test_every_package_has_a_layer():
    packages = {p.name for p in PKG.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert packages == set(LAYERS)


@pytest.mark.parametrize("package", sorted(LAYERS))
def test_a_package_imports_only_the_layers_below_it(package):
    allowed = LAYERS[package] | {package}
    bad = []
    for path in package_files(package):
        for name in imports_of(path):
            parts = name.split(".")
            if parts[0] == "cone_mj" and len(parts) > 1 and (PKG / parts[1]).is_dir() and parts[1] not in allowed:
                bad.append(f"{path.relative_to(PKG.parent)} imports {name}")
    assert bad == []


def test_evo_never_imports_mujoco_or_dm_control():
    bad = [f"{p.name}: {n}" for p in package_files("evo") for n in imports_of(p)
           if n.split(".")[0] in ("mujoco", "dm_control", "dm_env")]
    assert bad == []
    code = ("import sys, cone_mj.evo, cone_mj.evo.registry as r; r.methods(); "
            "print(sorted(m for m in ('mujoco', 'dm_control') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_nothing_imports_hydras_private_api():
    bad = [str(p) for p in PKG.rglob("*.py") if any(n.startswith("hydra._internal") for n in imports_of(p))]
    assert bad == []
