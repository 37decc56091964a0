"""A run directory as such: the names of its files, writing them whole or not at all, reserving a fresh one
and removing one Hydra made for a run that never started (its lock: `rundir.lock`)."""

from __future__ import annotations

import datetime as _dt
import errno
import itertools
import os
import shutil
from pathlib import Path

CONFIG = "config.yaml"  # the resolved config (everything but Hydra's node)
METRICS = "metrics.csv"  # one row per generation
BEST_TEAM = "best_team.npz"  # the run's best team (no pickle)
SUMMARY = "summary.json"
CHECKPOINT = "checkpoint"  # folder: state.npz + state.json
VERSIONS = (
    "versions.json"  # the versions a run was started with (python, cone_mj and its git commit, mujoco, ...)
)
CURVES = "curves.png"  # at the end (render=true): fitness and capture fitness per generation
VIDEO = "capture.mp4"  # at the end (render=true): the best team on one held-out lifetime, top view
STILL = "capture.png"  # at the end (render=true): that video's frame of the first capture (or its last frame)
RENDERED = (CURVES, VIDEO, STILL)
LOCK = ".lock"  # held (flock) by the one process running the run; the kernel frees it when that process dies
HYDRA_DIR = ".hydra"  # Hydra's record of a job: config.yaml, hydra.yaml, overrides.yaml
LOG = "cone_mj.log"  # the job's log (Hydra's job logging)
HYDRA_FILES = {HYDRA_DIR, LOG}  # what Hydra itself writes into a run directory
OVERRIDES = f"{HYDRA_DIR}/overrides.yaml"  # Hydra's copy of the command line's overrides
MULTIRUN = "multirun.yaml"  # Hydra's record of a sweep, in the sweep's directory
TRANSFER = "transfer.json"  # cone_mj.campaign.transfer: the best team in both physics
RECONSTRUCTED = "RECONSTRUCTED.md"  # a run folder rebuilt from tidy CSVs (cone_mj.campaign.tidy) says so
RUN_FILES = (CONFIG, VERSIONS, METRICS, BEST_TEAM, SUMMARY, CHECKPOINT, *RENDERED)
TMP_SUFFIX = ".tmp"  # atomic_write's temporary files: .<name>.<pid>-<n>.tmp beside the target
_TMP_SERIAL = itertools.count()


def stamp() -> str:
    return _dt.datetime.now().strftime("%Y%m%d-%H%M%S")


_RESERVED: list[
    tuple[Path, list[Path]]
] = []  # this process's reserved directories and the parents made for them


def reserve(base: str | Path) -> Path:
    """Create and return a fresh directory `base` (or `base-1`, `base-2`, ...); an existing one is never
    reused."""
    base = Path(base)
    parents = missing_parents(base)
    base.parent.mkdir(parents=True, exist_ok=True)
    path, k = base, 1
    while True:
        try:
            path.mkdir()
            register(path, parents)
            return path
        except FileExistsError:
            path, k = Path(f"{base}-{k}"), k + 1


def register(path: Path, parents: list[Path]) -> None:
    """Count a directory this process made (and the parents made for it) as reserved: removed again if
    unused."""
    _RESERVED.append((Path(path), parents))


def forget_reservations() -> None:
    """Forget this process's reserved directories (a command that ended keeps what it made)."""
    _RESERVED.clear()


def _unused(path: Path) -> bool:
    """True when `path` holds no run: only Hydra's files (multirun.yaml, .hydra/) and job directories without
    one."""
    kept = (*HYDRA_FILES, LOCK, MULTIRUN)
    return path.is_dir() and all(p.name in kept or only_hydra_files(p) for p in path.iterdir())


def release_unused() -> list[Path]:
    """Remove the directories this process reserved that no run has used (a sweeper or launcher failed after
    the sweep directory was reserved), with the parents made for them; return those removed."""
    removed = []
    while _RESERVED:
        path, parents = _RESERVED.pop()
        if _unused(path):
            shutil.rmtree(path)
            removed.append(path)
            remove_empty(parents)
    return removed


def missing_parents(path: str | Path) -> list[Path]:
    """The ancestors of `path` that do not exist yet, innermost first (what `reserve` will create)."""
    return [d for d in Path(path).parents if not d.exists() and d != Path(".")]


def remove_empty(dirs: list[Path]) -> None:
    """Remove those of `dirs` (innermost first) that are empty, so a run that never started leaves no
    trace."""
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


def atomic_write(target: str | Path, data: bytes, *, exclusive: bool = False) -> None:
    """Write `data` to `target` whole or not at all: a temporary file in the same directory, flushed and
    fsynced, then renamed over the target (os.replace), so a full disk or a kill leaves the previous file (or
    none), never part of one. Every file the runner writes into a run directory goes through here; `exclusive`
    refuses (FileExistsError) to replace an existing target."""
    target = Path(target)
    if exclusive and target.exists():
        raise FileExistsError(errno.EEXIST, "a run never replaces this file", str(target))
    tmp = target.with_name(f".{target.name}.{os.getpid()}-{next(_TMP_SERIAL)}{TMP_SUFFIX}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:  # a full disk: the partial file goes, the target is untouched
        tmp.unlink(missing_ok=True)
        raise
    fsync_dir(target.parent)


def fsync_dir(path: Path) -> None:
    """Make a rename in `path` durable (best effort: some filesystems cannot fsync a directory)."""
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
