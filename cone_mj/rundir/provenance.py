"""versions.json: the versions of Python, cone_mj (and its git commit) and the packages that can change a run's
numbers, recorded when a run starts and compared when it resumes."""

from __future__ import annotations

import json
import platform
import subprocess
from pathlib import Path

from cone_mj.rundir.files import VERSIONS, atomic_write

# the packages whose versions can change a run's numbers
VERSIONED = ("cone_mj", "mujoco", "dm_control", "numpy", "hydra-core")
# the ones whose change alters physics or numerics: a resume under another version is refused unless allowed
NUMERIC = ("mujoco", "numpy")


def versions(extra: tuple[str, ...] = ()) -> dict:
    """The versions of Python and of the packages that can change a run's numbers (and of `extra` ones), in
    this process."""
    from importlib import metadata

    found = {"python": platform.python_version()}
    for name in (*VERSIONED, *extra):
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = None
    found["cone_mj_commit"] = source_commit()
    found["cpu"], found["numpy_simd"] = cpu_model(), numpy_simd()
    return found


def cpu_model() -> str | None:
    """The CPU's model name: numpy picks its SIMD kernels by CPU, and some of them reach results
    (docs/reproducibility.md, "Across CPUs")."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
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


def source_commit() -> str | None:
    """The git commit of the cone_mj source this process runs (+ '-dirty' with uncommitted changes to tracked
    files), or None outside a git checkout: which code made a run, beyond the package version."""
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=5)  # fmt: skip
        if head.returncode:
            return None
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    return head.stdout.strip() + ("-dirty" if dirty else "")


def write_versions(run_dir: Path, extra: tuple[str, ...] = ()) -> None:
    """Record this process's versions (and those of `extra` packages, e.g. eval=warp's) in a new run directory."""
    atomic_write(Path(run_dir) / VERSIONS, (json.dumps(versions(extra), indent=1) + "\n").encode())


def version_changes(run_dir: str | Path, only: tuple[str, ...] | None = None) -> list[str]:
    """'name recorded -> now' for each version (of `only`, default all) that differs from the run's
    versions.json (none when absent)."""
    try:
        recorded = json.loads((Path(run_dir) / VERSIONS).read_text())
    except (OSError, ValueError):
        return []
    if not isinstance(recorded, dict):
        return []
    now = versions()  # a key the run did not record (cone_mj_commit before 2026-12-15) is not a change
    return [f"{k} {recorded[k]} -> {v}" for k, v in now.items()
            if k in recorded and recorded[k] != v and (only is None or k in only)]  # fmt: skip
