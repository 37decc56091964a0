"""Checks that this Python and its installed packages match lock/requirements.txt; one line on a mismatch.

Run by `make setup`, `make run` and `make test` with the venv's Python (stdlib plus `packaging`, which the
lock holds); `--python-only` checks just the interpreter, before the venv exists.
"""

from __future__ import annotations

import argparse
import re
import sys
from importlib import metadata
from pathlib import Path

SUPPORTED = ((3, 11), (3, 12))  # pyproject.toml: requires-python = ">=3.11,<3.13"
LINE = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;]+)\s*(?:;\s*(.+))?$")


def normalize(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def read_lock(path: Path) -> list[tuple[str, str, str | None]]:
    """(name, version, marker) for every pinned line of a uv/pip-tools requirements file."""
    out = []
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if not line or line.startswith("#") or line.startswith("-"):
            continue
        m = LINE.match(line)
        if m is None:
            raise ValueError(f"{path}: not a pinned requirement: {line!r}")
        out.append((normalize(m.group(1)), m.group(2), m.group(3)))
    return out


def locked_for_this_python(path: Path) -> dict[str, str]:
    """The lock's pins whose environment markers hold for the running interpreter and platform."""
    from packaging.markers import Marker

    pins: dict[str, str] = {}
    for name, version, marker in read_lock(path):
        if marker is None or Marker(marker).evaluate():
            pins[name] = version
    return pins


def python_problem() -> str | None:
    v = sys.version_info[:2]
    if v in SUPPORTED:
        return None
    have = ".".join(map(str, v))
    allowed = ", ".join(".".join(map(str, s)) for s in SUPPORTED)
    return (
        f"Python {have} ({sys.executable}) is not one the lock covers ({allowed}): "
        f"run `make clean` then `make PYTHON=python3.11 setup`"
    )


def drift(path: Path) -> list[str]:
    """'name installed X, lock Y' for every locked package whose installed version differs or is missing."""
    bad = []
    for name, want in sorted(locked_for_this_python(path).items()):
        try:
            have = metadata.version(name)
        except metadata.PackageNotFoundError:
            have = "missing"
        if have != want:
            bad.append(f"{name} {have} (lock {want})")
    return bad


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("lock", nargs="?", default=str(Path(__file__).with_name("requirements.txt")))
    ap.add_argument("--python-only", action="store_true", help="check the interpreter only")
    args = ap.parse_args(argv)
    problem = python_problem()
    if problem:
        print(f"lock: {problem}", file=sys.stderr)
        return 2
    if args.python_only:
        return 0
    lock = Path(args.lock)
    if not lock.is_file():
        print(f"lock: {lock} does not exist: run `make lock` to write it", file=sys.stderr)
        return 2
    bad = drift(lock)
    if bad:
        shown = ", ".join(bad[:4]) + (f" and {len(bad) - 4} more" if len(bad) > 4 else "")
        print(
            f"lock: the venv differs from {lock}: {shown}; run `make clean setup` to reinstall from the lock",
            file=sys.stderr,
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
