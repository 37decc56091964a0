"""How far a campaign's unfinished job is, for the queue's `--dry-run`: whether a live process runs it now,
the generations done, their pace and the time left, so whoever picks the campaign up sees what is in
flight."""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd

from cone_mj import rundir
from cone_mj.core.progress import spoken

PROC_LOCKS = Path("/proc/locks")
RECENT = 10  # generations the pace is read from


def running(run_dir: Path, proc_locks: Path = PROC_LOCKS) -> bool:
    """True when a live process holds the run directory's lock. Read from the kernel's lock table, never by
    taking the lock: a queue claiming the run at that instant would otherwise find it busy. False where there
    is no such table (not Linux) or no lock file."""
    try:
        st = (run_dir / rundir.LOCK).stat()
        table = proc_locks.read_text()
    except OSError:
        return False
    want = (os.major(st.st_dev), os.minor(st.st_dev), st.st_ino)
    for line in table.splitlines():  # "1: FLOCK  ADVISORY  WRITE 2181 fe:00:5440328 0 EOF"
        for field in line.split():
            parts = field.split(":")
            if len(parts) == 3 and _device_inode(parts) == want:
                return True
    return False


def _device_inode(parts: list[str]) -> tuple[int, int, int] | None:
    try:
        return int(parts[0], 16), int(parts[1], 16), int(parts[2])
    except ValueError:
        return None


def summary(run_dir: Path) -> str:
    """How far the run is, from its metrics.csv and config.yaml, e.g. '4 of 50 generations done; 170 s a
    generation, median of the last 4; about 2 h 10 min left'; what it cannot read is left out, never an
    error."""
    try:
        metrics = pd.read_csv(run_dir / rundir.METRICS)
    except (OSError, pd.errors.EmptyDataError, pd.errors.ParserError):
        return "no generation done"
    done = len(metrics)
    try:
        total = int(rundir.read_config(run_dir)["protocol"]["generations"])
    except (OSError, ValueError, KeyError, TypeError):
        total = None
    parts = [f"{done} of {total} generations done" if total else f"{done} generation{'s' * (done != 1)} done"]
    seconds = pd.to_numeric(metrics.get("seconds", pd.Series(dtype=float)), errors="coerce").dropna()
    # the recent pace: a run's speed moves with the machine's load and the task's contacts
    if not seconds.empty:
        pace = float(seconds.iloc[-RECENT:].median())
        parts.append(f"{pace:.0f} s a generation, median of the last {min(len(seconds), RECENT)}")
        if total and total > done:
            parts.append(f"about {spoken((total - done) * pace)} left")
    return "; ".join(parts)
