"""Run directories under runs/: names, reservation, the files of a run, cleanup of empty Hydra dirs."""

from __future__ import annotations

import contextlib
import datetime as _dt
import fcntl
import json
import os
import platform
import shutil
import subprocess
from pathlib import Path

import yaml

CONFIG = "config.yaml"  # the resolved config (everything but Hydra's node)
METRICS = "metrics.csv"  # one row per generation
BEST_TEAM = "best_team.npz"  # the run's best team (no pickle)
SUMMARY = "summary.json"
CHECKPOINT = "checkpoint"  # folder: state.npz + state.json
VERSIONS = "versions.json"  # the versions a run was started with (python, cone_mj and its git commit, mujoco, ...)
CURVES = "curves.png"  # at the end (render=true): fitness and capture fitness per generation
VIDEO = "capture.mp4"  # at the end (render=true): the best team on one held-out lifetime, top view
STILL = "capture.png"  # at the end (render=true): that video's frame of the first capture (or its last frame)
RENDERED = (CURVES, VIDEO, STILL)
LOCK = ".lock"  # held (flock) by the one process running the run; the kernel frees it when that process dies
HYDRA_FILES = {".hydra", "cone_mj.log"}  # what Hydra itself writes into a run directory
RUN_FILES = (CONFIG, VERSIONS, METRICS, BEST_TEAM, SUMMARY, CHECKPOINT, *RENDERED)
# the packages whose versions can change a run's numbers
VERSIONED = ("cone_mj", "mujoco", "dm_control", "numpy", "hydra-core")
# the ones whose change alters physics or numerics: a resume under another version is refused unless allowed
NUMERIC = ("mujoco", "numpy")


def stamp() -> str:
    return _dt.datetime.now().strftime("%Y%m%d-%H%M%S")


def reserve(base: str | Path) -> Path:
    """Create and return a fresh directory `base` (or `base-1`, `base-2`, ...); an existing one is never reused."""
    base = Path(base)
    base.parent.mkdir(parents=True, exist_ok=True)
    path, k = base, 1
    while True:
        try:
            path.mkdir()
            return path
        except FileExistsError:
            path, k = Path(f"{base}-{k}"), k + 1


def missing_parents(path: str | Path) -> list[Path]:
    """The ancestors of `path` that do not exist yet, innermost first (what `reserve` will create)."""
    return [d for d in Path(path).parents if not d.exists() and d != Path(".")]


def remove_empty(dirs: list[Path]) -> None:
    """Remove those of `dirs` (innermost first) that are empty, so a run that never started leaves no trace."""
    for d in dirs:
        if d.is_dir() and not any(d.iterdir()):
            d.rmdir()


def only_hydra_files(path: str | Path) -> bool:
    """True when `path` holds nothing but what Hydra writes (.hydra/, the job log), or nothing."""
    path = Path(path)
    return path.is_dir() and all(p.name in HYDRA_FILES or p.name == LOCK for p in path.iterdir())


def remove_if_empty_run(path: str | Path) -> bool:
    """Remove a run directory that holds nothing but Hydra's own files; return whether it was removed."""
    path = Path(path)
    if not only_hydra_files(path):
        return False
    shutil.rmtree(path)
    return True


def holds_run(path: str | Path) -> bool:
    """True when `path` already holds (part of) a cone_mj run."""
    path = Path(path)
    return path.is_dir() and any((path / name).exists() for name in RUN_FILES)


class Busy(RuntimeError):
    """The run directory is being run by another process (one line)."""


@contextlib.contextmanager
def lock(run_dir: str | Path):
    """Hold the run directory's lock for the block; Busy at once when another process holds it."""
    path = Path(run_dir) / LOCK
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise Busy(f"run directory {run_dir} is in use by another cone-mj process (pid {holder}): "
                       "wait for it to end; two processes must never run one directory") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)  # closing releases the lock


def write_config(run_dir: Path, config: dict) -> None:
    """Write the resolved config; refuses to replace an existing one."""
    target = Path(run_dir) / CONFIG
    with open(target, "x") as f:  # "x": never overwrite
        yaml.safe_dump(config, f, sort_keys=False)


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
    return found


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


def write_versions(run_dir: Path) -> None:
    """Record this process's versions in a new run directory."""
    atomic_write_bytes(Path(run_dir) / VERSIONS, (json.dumps(versions(), indent=1) + "\n").encode())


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


def read_config(run_dir: str | Path) -> dict:
    """The resolved config of an existing run directory; ValueError when it is not one."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ValueError(f"resume={str(run_dir)!r} is not allowed: no such run directory")
    target = run_dir / CONFIG
    if not target.is_file():
        raise ValueError(f"resume={str(run_dir)!r} is not allowed: it is not a cone_mj run directory (no {CONFIG})")
    try:
        data = yaml.safe_load(target.read_text())
    except yaml.YAMLError as e:
        raise ValueError(f"{target} is damaged: {str(e).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{target} is damaged: it is not a mapping")
    return data


def atomic_write_bytes(target: Path, data: bytes) -> None:
    """Write `data` to `target` through a temporary file and os.replace (readers never see half a file)."""
    target = Path(target)
    tmp = target.with_name(target.name + ".tmp")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
    except BaseException:  # a full disk: no partial file is left, the target is untouched
        tmp.unlink(missing_ok=True)
        raise
    os.replace(tmp, target)


def fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
