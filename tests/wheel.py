"""The project built as a real wheel and installed alone into a directory, for the tests of what a pip install
ships (tests/test_packaging.py, tests/env/test_rl_toolchain.py)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def install_wheel(tmp_path: Path) -> tuple[Path, Path]:
    """(the wheel built into tmp_path, tmp_path/site where it is installed without its dependencies)."""
    pip = [sys.executable, "-m", "pip"]
    wheel_cmd = [
        *pip,
        "wheel",
        "--quiet",
        "--no-deps",
        "--no-build-isolation",
        str(ROOT),
        "-w",
        str(tmp_path),
    ]
    subprocess.run(wheel_cmd, check=True, capture_output=True)
    wheel = next(tmp_path.glob("cone_mj-*.whl"))
    target = tmp_path / "site"
    install = [*pip, "install", "--quiet", "--no-deps", "--target", str(target), str(wheel)]
    subprocess.run(install, check=True, capture_output=True)
    return wheel, target
