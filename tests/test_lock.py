"""The lock: make setup installed exactly lock/requirements.txt; the lock keeps lock/pins.in; the checker's
lines."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "lock"))
import check  # noqa: E402  (lock/check.py: stdlib + packaging, run by make before the package is installed)

LOCK = ROOT / "lock" / "requirements.txt"


def test_the_installed_physics_and_numerics_equal_the_lock():
    from importlib import metadata

    import dm_control  # noqa: F401
    import mujoco
    import numpy as np

    pins = check.locked_for_this_python(LOCK)
    assert mujoco.__version__ == pins["mujoco"] and np.__version__ == pins["numpy"]
    assert metadata.version("dm-control") == pins["dm-control"]
    assert check.drift(LOCK) == [], "the venv differs from the lock: run make clean setup"


def test_the_lock_keeps_every_pin_and_every_declared_dependency():
    import tomllib

    from packaging.requirements import Requirement

    pins = check.locked_for_this_python(LOCK)
    for line in (ROOT / "lock" / "pins.in").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, version = line.partition("==")
            assert pins[check.normalize(name)] == version.strip(), line
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    for spec in project["dependencies"] + project["optional-dependencies"]["dev"]:
        req = Requirement(spec)
        assert req.specifier.contains(pins[check.normalize(req.name)]), (
            f"{spec}: lock has {pins.get(req.name)}"
        )


def test_a_venv_that_differs_from_the_lock_is_one_line(tmp_path):
    from importlib import metadata

    lock = tmp_path / "requirements.txt"
    lock.write_text(
        f"numpy=={metadata.version('numpy')}\n    # via x\nmujoco==0.0.1\n"
        "no-such-package-xyz==1.0 ; python_version >= '3.0'\nwinonly==1.0 ; sys_platform == 'win32'\n"
    )
    assert check.drift(lock) == [
        "mujoco " + metadata.version("mujoco") + " (lock 0.0.1)",
        "no-such-package-xyz missing (lock 1.0)",
    ]
    res = subprocess.run(
        [sys.executable, str(ROOT / "lock" / "check.py"), str(lock)], capture_output=True, text=True
    )
    assert res.returncode == 1 and res.stdout == "" and res.stderr.count("\n") == 1
    assert "mujoco" in res.stderr and "(lock 0.0.1)" in res.stderr and "make clean setup" in res.stderr
    res = subprocess.run(
        [sys.executable, str(ROOT / "lock" / "check.py"), str(tmp_path / "none.txt")],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 2 and "does not exist" in res.stderr and "make lock" in res.stderr


def test_a_python_the_lock_does_not_cover_is_one_line(monkeypatch):
    assert check.python_problem() is None
    monkeypatch.setattr(sys, "version_info", (3, 13, 0, "final", 0))
    msg = check.python_problem()
    assert msg.startswith("Python 3.13 ") and "3.11, 3.12" in msg and "make PYTHON=python3.11" in msg


def test_a_line_that_is_not_a_pin_is_refused(tmp_path):
    bad = tmp_path / "r.txt"
    bad.write_text("mujoco>=4\n")
    with pytest.raises(ValueError, match="not a pinned requirement: 'mujoco>=4'"):
        check.read_lock(bad)
