"""Continue a campaign from its spec: resume what was interrupted, start what is missing, collect what
finished.

`python -m cone_mj.campaign.queue docs/results/<campaign>/campaign.yaml --work DIR` reads the spec (each
experiment's overrides, methods, seeds and the commit it runs from; none: this checkout), finds each job's
state (committed under `runs/<experiment>/`, finished or interrupted somewhere under DIR, or not started) and
runs the rest as one-worker runs in `--lanes` lanes that take the jobs in the spec's order from one shared
queue, each from its commit's worktree (`--code COMMIT=DIR`, else DIR/src-<commit>), collecting each run as it
finishes. A lane holds a job's lock file while it runs it, so a second queue on the same DIR takes the other
jobs. SIGTERM (or Ctrl-C) stops the queue and its runs after their last checkpoint; `--park --park-dir DIR`
stops it and copies the interrupted runs into DIR (storage that outlives the machine, never the repository:
cone_mj.campaign.parking), from where the next queue given `--park-dir DIR`, on any machine, resumes them. A
campaign that moves machines or outlives a session continues with the same command; `--dry-run` shows the
plan. Nothing here runs git: `python tools/campaign.py` runs this queue after making the pinned commits'
worktrees, and with `--commit` commits each collected run as it lands (its folder alone); without it
committing stays with the person (`git add docs/results/<campaign>/runs`).
"""

from __future__ import annotations

import argparse
import queue
import signal
import sys
import threading
from collections.abc import Callable
from pathlib import Path

from cone_mj.campaign import in_flight, parking
from cone_mj.campaign.lanes import PROG, Queue, Then, lane
from cone_mj.campaign.spec_file import (
    WORKTREE_PREFIX,
    CampaignJob,
    SpecError,
    code_dirs,
    expand,
    read_spec,
    states,
)
from cone_mj.core import messages


def _park(jobs: list[CampaignJob], runs: Path, work: Path, parked: Path) -> int:
    """Stop the queues on work, then copy every interrupted run into parked/ (to be committed)."""
    stopped = parking.stop_queues(work)
    if stopped:
        print(f"{PROG}: stopped the queue{'s' if len(stopped) > 1 else ''} {', '.join(map(str, stopped))}")
    plan = states(jobs, runs, work, parked)
    lines = [
        parking.park(d, parked / job.experiment / job.name) for job, state, d in plan if state == "resume"
    ]
    for line in lines or ["nothing to park: no interrupted run under --work"]:
        print(f"{PROG}: {line}")
    if any(line.startswith("parked ") for line in lines):
        print(f"{PROG}: the next queue resumes them with --park-dir {parked}")
    return 0


def _code(pairs: list[str]) -> dict[str, Path]:
    """--code COMMIT=DIR, each: commit -> DIR; SpecError naming a malformed one."""
    given = {}
    for pair in pairs:
        commit, sep, path = pair.partition("=")
        if not sep or not commit or not path:
            raise SpecError(
                f"--code={pair} is not allowed: it must be COMMIT=DIR (a worktree of that commit)"
            )
        given[commit] = Path(path).resolve()
    return given


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("spec", help="the campaign's campaign.yaml (its runs/ folder sits beside it)")
    p.add_argument("--work", required=True, help="where the run directories, worktrees and logs go")
    p.add_argument("--lanes", type=int, default=2, help="queues run side by side, one core each (default 2)")
    p.add_argument("--dry-run", action="store_true", help="print each job's state and stop")
    p.add_argument(
        "--code",
        action="append",
        default=[],
        metavar="COMMIT=DIR",
        help="the directory a pinned commit's jobs run from (default: WORK/src-COMMIT)",
    )
    p.add_argument(
        "--park",
        action="store_true",
        help="stop the queues on --work and copy their interrupted runs into --park-dir",
    )
    p.add_argument(
        "--park-dir",
        help="where parked runs go and are resumed from: storage that outlives the "
        "machine, never the repository (they hold checkpoints)",
    )
    return p.parse_args(argv)


def _pinned_code(spec: dict, work: Path, given: dict[str, Path], make) -> dict[str, Path]:
    """commit -> its worktree, for every pinned commit of the spec, each made once before any lane starts
    (their conf/ gives the jobs' keys) where `make` makes them; else the worktrees that exist."""
    commits = [str(e["commit"]) for e in spec.values() if e.get("commit") is not None]
    if make is None:  # nothing makes worktrees: the ones that exist (a job without one is refused later)
        found = {c: given.get(c) or work / f"{WORKTREE_PREFIX}{c}" for c in commits}
        return {c: Path(d) for c, d in found.items() if Path(d).is_dir()}
    return code_dirs(commits, work, given, make)


def _conf(code: Path | None) -> Path | None:
    """A worktree's conf/ (what its commit composes), None without one (this checkout's)."""
    return code / "conf" if code is not None and (code / "conf").is_dir() else None


def main(
    argv: list[str] | None = None, code: Callable[[str], Path] | None = None, then: Then | None = None
) -> int:
    """The queue; `code(commit)` gives a pinned commit's worktree not given by --code (tools/campaign.py makes
    it), `then(run, experiment)` runs after each collected run (tools/campaign.py commits it)."""
    args = _arguments(argv)
    try:
        if args.lanes < 1:
            raise SpecError(f"--lanes={args.lanes} is not allowed: it must be an integer >= 1")
        if args.park and args.dry_run:
            raise SpecError(
                "--park and --dry-run are not allowed together: --dry-run shows what --park would keep"
            )
        spec_path = Path(args.spec).resolve()
        runs, work = spec_path.parent / "runs", Path(args.work).resolve()
        parked = Path(args.park_dir).resolve() if args.park_dir else None
        if args.park and parked is None:
            raise SpecError(
                "--park needs --park-dir DIR: parked runs hold checkpoints, which never go into the "
                "repository"
            )
        if parked is not None and parking.in_repository(parked):
            raise SpecError(
                f"--park-dir={args.park_dir} is not allowed: it is inside a git repository, and parked "
                "runs hold checkpoints, which are never committed"
            )
        if work.exists() and not work.is_dir():
            raise SpecError(f"--work={args.work} is not allowed: it is a file, not a directory")
        given = _code(args.code)
        spec = read_spec(spec_path)
        code_of = _pinned_code(spec, work, given, code)
        jobs = expand(spec, conf_of=lambda commit: _conf(code_of.get(commit)))
        if args.park:
            return _park(jobs, runs, work, parked)
        plan = states(jobs, runs, work, parked)
        todo = [t for t in plan if t[1] != "done"]
        pinned = [] if args.dry_run else [job.commit for job, _, _ in todo if job.commit is not None]
        code_of = code_dirs(pinned, work, {**given, **code_of}, code, args.spec)  # each todo job's code
    except SpecError as e:
        messages.error(str(e), PROG)
        return 2
    live = 0
    for job, state, run_dir in plan:
        shown, extra = state, ""
        # in flight or interrupted: how far, and whether a process runs it now
        if state in ("resume", "unpark"):
            shown = "running" if state == "resume" and in_flight.running(run_dir) else state
            live, extra = live + (shown == "running"), f"  ({in_flight.summary(run_dir)})"
        print(f"{shown:8} {job.experiment}/{job.name}  {run_dir}{extra}")
    now = f" ({live} of them running now)" if live else ""
    print(f"{PROG}: {len(plan) - len(todo)} of {len(plan)} done; {len(todo)} to collect, resume or run{now}")
    if args.dry_run or not todo:
        return 0
    # stable: the spec's order within
    todo.sort(key=lambda t: ("collect", "resume", "unpark", "new").index(t[1]))
    q = Queue(queue.SimpleQueue(), runs, work, parked, code_of, then)
    for t in todo:
        q.tasks.put(t)  # one queue the lanes share: a lane that ends a short job takes the next one
    pid_file = parking.register(work)
    # signals reach only the main thread's handlers
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, q.terminate) if in_main else None
    threads = [threading.Thread(target=lane, args=(q,)) for _ in range(min(args.lanes, len(todo)))]
    try:
        for t in threads:
            t.start()
        while any(t.is_alive() for t in threads):
            try:
                for t in threads:
                    t.join(timeout=0.5)
            # Ctrl-C: the terminal's SIGINT reached the runs too (one process group)
            except KeyboardInterrupt:
                q.stop.set()
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)
        pid_file.unlink(missing_ok=True)
    if q.stop.is_set():
        print(
            f"{PROG}: stopped; the same command continues, and --park --park-dir DIR keeps the interrupted "
            f"runs on storage outside the repository (for another machine)"
        )
        return 128 + signal.SIGTERM
    return 0


if __name__ == "__main__":
    sys.exit(main())
