"""The queue's lanes: each takes the next job from the one queue they share, claims it (a lock file under
work/locks/), runs it from its commit's code, collects the run and hands it to the queue's `then` hook."""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import os
import queue
import shutil
import signal
import subprocess
import threading
from collections.abc import Callable
from pathlib import Path

from cone_mj import rundir
from cone_mj.campaign import parking
from cone_mj.campaign.spec_file import CampaignJob, states
from cone_mj.core.checks import one_line

PROG = "python -m cone_mj.campaign.queue"
# after each collected run (its folder, its experiment): a line to print
Then = Callable[[Path, str], str | None]


@dataclasses.dataclass
class Queue:
    """What the lanes share: the jobs, where they go, the worktrees, the print lock and the running
    children."""

    tasks: queue.SimpleQueue
    runs: Path
    work: Path
    parked: Path | None
    code_of: dict[str, Path]  # a pinned commit -> the directory its jobs import cone_mj from
    # run after each collected run, under the print lock (tools/campaign.py: git commit)
    then: Then | None = None
    lock: threading.Lock = dataclasses.field(default_factory=threading.Lock)
    stop: threading.Event = dataclasses.field(default_factory=threading.Event)
    children: set = dataclasses.field(default_factory=set)

    def say(self, line: str) -> None:
        with self.lock:
            print(f"{PROG}: {line}", flush=True)

    def terminate(self, signum=signal.SIGTERM, frame=None) -> None:
        """SIGTERM to the queue: no new job starts, and the running ones stop (after their last
        checkpoint)."""
        self.stop.set()
        for child in list(self.children):
            child.send_signal(signal.SIGTERM)


def _call(cmd: list[str], env: dict, log, q: Queue) -> int:
    """Run one job's process to its end (or the queue's stop); its exit code."""
    child = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    q.children.add(child)
    if q.stop.is_set():  # the stop came between the lane's check and the start
        child.send_signal(signal.SIGTERM)
    try:
        return child.wait()
    finally:
        q.children.discard(child)


def lane(q: Queue) -> None:
    """One core's queue: take the next job the other lanes have not taken, until none is left or the queue
    stops."""
    logs = q.work / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    while not q.stop.is_set():
        try:
            job, state, run_dir = q.tasks.get_nowait()
        except queue.Empty:
            return
        with _claim(q.work, job) as held:
            if not held:
                q.say(f"{job.experiment}/{job.name} skipped: another queue on this --work runs it")
                continue
            # as it stands now, not as planned
            job, state, run_dir = states([job], q.runs, q.work, q.parked)[0]
            if state != "done":
                _run_and_collect(job, state, run_dir, logs, q)


@contextlib.contextmanager
def _claim(work: Path, job: CampaignJob):
    """True while this process holds the job's lock file under work/locks/ (False: another queue holds it), so
    two queues on one --work never run, resume or collect the same job at once."""
    locks = work / "locks"
    locks.mkdir(parents=True, exist_ok=True)
    with open(locks / f"{job.experiment}_{job.name}.lock", "w") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            yield False
            return
        yield True  # the lock goes with the file's closing


def _run_and_collect(job: CampaignJob, state: str, run_dir: Path, logs: Path, q: Queue) -> None:
    """Run a new or interrupted job to its end (a one-worker run from its commit's worktree), then collect it
    and delete its parked copy."""
    if state == "unpark":
        run_dir = parking.unpark(run_dir, q.work / job.experiment / job.name)
        q.say(f"{job.experiment}/{job.name} unparked into {run_dir}")
        state = "resume"
    if state in ("new", "resume"):
        env = dict(os.environ)
        if job.commit is not None:  # the job's own code, apart from the checkout
            # PYTHONSAFEPATH: `python -m` would otherwise put the working directory (the checkout, whose
            # cone_mj then shadows the worktree's) first on sys.path
            env["PYTHONPATH"], env["PYTHONSAFEPATH"] = str(q.code_of[job.commit]), "1"
        cmd = job.command(run_dir) if state == "new" else job.resume_command(run_dir)
        with open(logs / f"{job.experiment}_{job.name}.log", "a") as log:
            code = _call(cmd, env, log, q)
        q.say(f"{job.experiment}/{job.name} ended with exit code {code}")
        if code != 0:
            return
    from cone_mj.campaign.collect import collect

    with q.lock:
        try:
            written, skipped = collect([run_dir], q.runs / job.experiment)
        except (ValueError, OSError) as e:  # e.g. another run already committed under this name
            written, skipped = [], [f"{run_dir}: not collected: {one_line(e)}"]
        for line in [*map(str, written), *skipped]:
            print(f"{PROG}: collect {line}", flush=True)
        for line in [q.then(run, job.experiment) for run in written] if q.then is not None else []:
            if line:
                print(f"{PROG}: {line}", flush=True)
    _drop_parked(job, q)


def _drop_parked(job: CampaignJob, q: Queue) -> None:
    """A committed job's parked copy is no longer needed: delete it (the person commits the deletion)."""
    copy = None if q.parked is None else q.parked / job.experiment / job.name
    if copy is not None and copy.is_dir() and (q.runs / job.experiment / job.name / rundir.SUMMARY).is_file():
        shutil.rmtree(copy)
        q.say(f"{job.experiment}/{job.name}: its parked copy {copy} is deleted (commit the deletion)")
