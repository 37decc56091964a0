"""The one home of version facts: cone_mj's own version (its installed metadata) and the versions a run
records in versions.json (Python, the packages that can change its numbers, the source commit, the CPU's numpy
kernels)."""

from __future__ import annotations

import platform
from importlib import metadata
from pathlib import Path

# the packages whose versions can change a run's numbers
VERSIONED = ("cone_mj", "mujoco", "dm_control", "numpy", "hydra-core")
# the ones whose change alters physics or numerics: a resume under another version is refused unless allowed
NUMERIC = ("mujoco", "numpy")
COMMIT = "cone_mj_commit"  # versions.json's key for the source commit (absent before 2026-12-15)


def package(name: str) -> str | None:
    """The installed version of the distribution `name`, or None when it is not installed."""
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def own() -> str:
    """cone_mj's own version: the installed package's metadata (pyproject.toml's `version`)."""
    return metadata.version("cone_mj")


def line() -> str:
    """cone_mj's version and the versions its results depend on, in one line (the CLI's --version)."""
    return (
        f"{own()} (mujoco {package('mujoco')}, numpy {package('numpy')}, python {platform.python_version()})"
    )


def recorded(extra: tuple[str, ...] = ()) -> dict:
    """What a run records in versions.json: the versions of Python and of the packages that can change its
    numbers (and of `extra` ones), the source commit, the CPU and numpy's SIMD kernels, in this process."""
    from cone_mj.core.commit import source_commit

    found = {"python": platform.python_version()}
    for name in (*VERSIONED, *extra):
        found[name] = package(name)
    found[COMMIT] = source_commit(Path(__file__).resolve().parent)
    found["cpu"], found["numpy_simd"] = cpu_model(), numpy_simd()
    return found


def cpu_model() -> str | None:
    """The CPU's model name: numpy picks its SIMD kernels by CPU, and some of them reach results
    (docs/reproducibility.md, "Across CPUs")."""
    try:
        for row in Path("/proc/cpuinfo").read_text().splitlines():
            if row.startswith("model name"):
                return row.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def numpy_simd() -> str | None:
    """The SIMD groups numpy dispatches to on this CPU beyond its baseline (e.g. 'X86_V3'), '' for none."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # a numpy without this (private) table: unknown, not a difference
        return None
    return " ".join(f for f in __cpu_dispatch__ if __cpu_features__.get(f))
