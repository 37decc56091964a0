"""Parking a campaign's unfinished runs on storage that outlives the machine, so a session that ends mid-run
loses nothing.

A machine that does not outlive its session takes its interrupted runs with it. The queue's `--park --park-dir
DIR` stops the queues on a work directory and copies each interrupted run (its checkpoint included) into
`DIR/<experiment>/<name>/`, on storage that outlives the machine and never inside a git repository (a campaign
commits no checkpoint); the next queue given `--park-dir DIR`, on any machine, copies it back under its work
directory, resumes it (bit for bit, as any resume) and deletes the parked copy once the run is collected.
"""

from __future__ import annotations

import os
import shutil
import signal
import tempfile
import time
from pathlib import Path

from cone_mj import rundir

QUEUE_PID = "queue-{pid}.pid"  # one per queue running on a work directory
# what a live queue's command line holds: cone_mj.campaign.queue, tools/campaign.py, an earlier campaign_queue
QUEUE_MARK = "campaign"


def copy_run(src: Path, dest: Path) -> None:
    """The run directory `src` (all but its lock and half-written files) as `dest`, whole or not at all:
    written aside, then renamed over an older `dest`."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", dir=dest.parent))
    os.chmod(tmp, 0o755)
    try:
        shutil.copytree(src, tmp, dirs_exist_ok=True, ignore=_lock_and_half_written)
        if dest.exists():
            old = dest.with_name(f".{dest.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            dest.rename(old)
            tmp.rename(dest)
            shutil.rmtree(old)
        else:
            tmp.rename(dest)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _lock_and_half_written(_directory: str, names: list[str]) -> list[str]:
    return [n for n in names if n == rundir.LOCK or n.endswith(rundir.TMP_SUFFIX)]


def in_repository(path: Path) -> bool:
    """Whether `path` (or the folder it would be made in) lies inside a git work tree: a `.git` above it (git
    is never run)."""
    for d in (path, *path.parents):
        if (d / ".git").exists():
            return True
    return False


def rows(run_dir: Path) -> int:
    """Generations the run's metrics.csv holds."""
    metrics = run_dir / rundir.METRICS
    return max(0, len(metrics.read_text().splitlines()) - 1) if metrics.is_file() else 0


def park(run_dir: Path, dest: Path) -> str:
    """Copy the interrupted run into its parked folder; one line saying what was done (a live run is left)."""
    try:
        with rundir.lock(run_dir):
            if dest.is_dir() and rows(dest) >= rows(run_dir):
                return f"already parked: {dest} ({rows(dest)} generations)"
            copy_run(run_dir, dest)
    except rundir.Busy as e:
        return f"not parked: {e}"
    return f"parked {run_dir} ({rows(dest)} generations) -> {dest}"


def unpark(parked: Path, dest: Path) -> Path:
    """The parked run copied to `dest` under the work directory (an older run there is kept, renamed)."""
    if dest.exists():
        n = 1
        while dest.with_name(f"{dest.name}.superseded-{n}").exists():
            n += 1
        dest.rename(dest.with_name(f"{dest.name}.superseded-{n}"))
    copy_run(parked, dest)
    return dest


def register(work: Path) -> Path:
    """This queue's pid file under the work directory, so `--park` can stop it."""
    work.mkdir(parents=True, exist_ok=True)
    path = work / QUEUE_PID.format(pid=os.getpid())
    path.write_text(f"{os.getpid()}\n")
    return path


def stop_queues(work: Path, timeout: float = 600.0) -> list[int]:
    """SIGTERM every live queue registered on `work` (it stops its runs after their last checkpoint) and wait
    for them to end; the pids stopped. Stale pid files (a queue of a machine gone) are removed."""
    stopped = []
    for path in sorted(work.glob(QUEUE_PID.format(pid="*"))) if work.is_dir() else []:
        try:
            pid = int(path.read_text().strip())
            alive = QUEUE_MARK in Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
        except (OSError, ValueError):
            alive = False
        if alive and pid != os.getpid():
            os.kill(pid, signal.SIGTERM)
            stopped.append(pid)
        else:
            path.unlink(missing_ok=True)
    deadline = time.monotonic() + timeout
    while any(map(_running, stopped)) and time.monotonic() < deadline:
        time.sleep(0.2)
    return stopped


def _running(pid: int) -> bool:
    """The process exists and has not ended (a zombie waiting for its parent has)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False
