"""A run directory's lock (flock on its `.lock`): one process runs a directory; the kernel frees it when that
process dies. A process holds a directory's lock once however often it takes it (the callback claims a new run
directory before Hydra writes into it; the runner takes it again), so only the holder ever writes or removes
anything there."""

from __future__ import annotations

import contextlib
import fcntl
import os
from pathlib import Path

from cone_mj.rundir.files import LOCK

_HELD: dict[
    str, list[int]
] = {}  # realpath of a run directory -> [fd of its lock, times taken by this process]


class Busy(RuntimeError):
    """The run directory is being run by another process (one line)."""


def acquire(run_dir: str | Path) -> None:
    """Take the run directory's lock for this process (again, when it holds it already); Busy at once when
    another process holds it."""
    key = os.path.realpath(run_dir)
    if key in _HELD:
        _HELD[key][1] += 1
        return
    fd = os.open(Path(run_dir) / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
        os.close(fd)
        raise Busy(
            f"run directory {run_dir} is in use by another cone-mj process (pid {holder}): "
            "wait for it to end; two processes must never run one directory"
        ) from None
    except BaseException:
        os.close(fd)
        raise
    _HELD[key] = [fd, 1]
    os.ftruncate(fd, 0)
    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)


def release(run_dir: str | Path) -> None:
    """Give back one taking of the lock; the last one closes it (closing releases the flock)."""
    key = os.path.realpath(run_dir)
    held = _HELD.get(key)
    if held is None:
        return
    held[1] -= 1
    if held[1] <= 0:
        del _HELD[key]
        os.close(held[0])


def release_all() -> None:
    """Release every lock this process holds (a command that ended)."""
    while _HELD:
        _, (fd, _) = _HELD.popitem()
        os.close(fd)


@contextlib.contextmanager
def lock(run_dir: str | Path):
    """Hold the run directory's lock for the block; Busy at once when another process holds it."""
    acquire(run_dir)
    try:
        yield
    finally:
        release(run_dir)
