"""A real wheel ships assets/ and conf/ inside the package, and paths resolve there."""

import subprocess
import sys
import zipfile

import pytest


def test_wheel_contains_assets_and_conf(tmp_path):
    pytest.importorskip("hatchling")
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                    str(root), "-w", str(tmp_path)], check=True, capture_output=True)
    wheel = next(tmp_path.glob("cone_mj-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "cone_mj/assets/mjcf/khepera.xml" in names
    assert "cone_mj/assets/mjcf/arena.xml" in names
    assert any(n.startswith("cone_mj/conf/") for n in names)
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(target),
                    str(wheel)], check=True, capture_output=True)
    probe = ("import cone_mj.core.paths as p; from cone_mj.world.builder import build; "
             "from cone_mj.world.config import WorldConfig; build(WorldConfig()); print(p.mjcf('arena.xml'))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, check=True, capture_output=True, text=True,
                         env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"})
    assert out.stdout.strip().startswith(str(target))
