"""Continue a campaign from its spec: resume what was interrupted, start what is missing, collect what finished.

`python -m cone_mj.experiment.campaign_queue docs/results/<campaign>/campaign.yaml --work DIR` reads the spec
(each experiment's overrides, methods, seeds and the commit it runs from; none: this checkout), finds each job's
state (committed under `runs/<experiment>/`, finished or interrupted somewhere under DIR, or not started) and runs
the rest as one-worker runs in `--lanes` lanes that take the jobs in the spec's order from one shared queue, each
from a worktree of its commit, collecting each run as it finishes. A lane holds a job's lock file while it runs
it, so a second queue on the same DIR takes the other jobs. SIGTERM (or Ctrl-C) stops the queue and its runs
after their last checkpoint; `--park` stops it and copies the interrupted runs into `parked/` beside `runs/`
(cone_mj.experiment.parking), from where the next queue, on any machine, resumes them.
A campaign that moves machines or outlives a session continues with the same command; `--dry-run` shows the
plan. Committing the collected (and parked) runs stays with the person (`git add docs/results/<campaign>`).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import fcntl
import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
from pathlib import Path

import yaml

from cone_mj import rundir
from cone_mj.core.checks import one_line
from cone_mj.experiment import parking

PROG = "python -m cone_mj.experiment.campaign_queue"
KEYS = {"overrides", "methods", "seeds", "commit", "verdict"}  # verdict: read by cone_mj.experiment.verdicts
VERDICT_KEYS = {"question", "focus", "against"}


class SpecError(ValueError):
    """A campaign spec that cannot be read (one line)."""


@dataclasses.dataclass(frozen=True)
class Job:
    experiment: str
    method: str
    seed: int
    overrides: tuple[str, ...]
    commit: str | None  # None: the running checkout's code
    name: str = ""  # <method>_<task tag>_seed<N>, as cone-mj-collect names the committed run
    identity: tuple = ()  # what a run directory must match to be this job's

    def command(self, run_dir: Path) -> list[str]:
        return [sys.executable, "-m", "cone_mj", *self.overrides, f"method={self.method}", f"seed={self.seed}",
                "workers=1", f"hydra.run.dir={run_dir}"]  # fmt: skip


def read_spec(path: str | Path) -> dict[str, dict]:
    """experiment -> {overrides, methods, seeds, commit}; SpecError naming the bad entry."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise SpecError(f"{path}: {one_line(e)}") from None
    experiments = data.get("experiments") if isinstance(data, dict) else None
    if not isinstance(experiments, dict) or not experiments:
        raise SpecError(f"{path}: it needs a mapping 'experiments: {{NAME: {{overrides, methods, seeds, commit}}}}'")
    for name, e in experiments.items():
        if not isinstance(e, dict) or set(e) - KEYS or not {"overrides", "methods", "seeds"} <= set(e):
            raise SpecError(f"{path}: experiment {name!r} needs overrides, methods, seeds (and may give commit)")
        seeds = e["seeds"]
        if not isinstance(seeds, list) or not seeds or any(type(s) is not int or s < 0 for s in seeds):
            raise SpecError(f"{path}: experiment {name!r}: seeds={seeds!r} is not allowed: a list of integers >= 0")
        for key in ("overrides", "methods"):
            if not isinstance(e[key], list) or not all(isinstance(v, str) for v in e[key]):
                raise SpecError(f"{path}: experiment {name!r}: {key} must be a list of strings")
        v = e.get("verdict")
        if v is not None and (not isinstance(v, dict) or set(v) - VERDICT_KEYS
                              or not all(isinstance(x, str) for x in v.values())):  # fmt: skip
            raise SpecError(f"{path}: experiment {name!r}: verdict={v!r} is not allowed: a mapping of "
                            f"{', '.join(sorted(VERDICT_KEYS))} to strings")  # fmt: skip
        if v is not None and v.get("focus", "cone") not in e["methods"]:
            raise SpecError(f"{path}: experiment {name!r}: verdict focus={v.get('focus', 'cone')!r} is not allowed: "
                            f"it must be one of its methods ({', '.join(e['methods'])})")  # fmt: skip
    return experiments


def identity(config: dict) -> tuple:
    """What makes two runs the same job: method, seed, task tag, protocol and its generations."""
    return (config["method"]["name"], int(config["seed"]), rundir.task_tag(config["task"]),
            config["protocol"]["name"], int(config["protocol"]["generations"]))  # fmt: skip


def expand(spec: dict[str, dict]) -> list[Job]:
    """Every job of the spec, experiment by experiment, seed-major; each composed once for its name."""
    from cone_mj.experiment.campaign import name_of
    from cone_mj.experiment.cli import UsageError, compose
    from cone_mj.experiment.schema import to_plain

    jobs = []
    for exp, e in spec.items():
        for seed in e["seeds"]:
            for method in e["methods"]:
                overrides = tuple(e["overrides"])
                try:
                    config = to_plain(compose([*overrides, f"method={method}", f"seed={seed}"]))
                except UsageError as err:
                    raise SpecError(f"experiment {exp!r}, method={method} seed={seed}: {err}") from None
                commit = None if e.get("commit") is None else str(e["commit"])
                jobs.append(Job(exp, method, seed, overrides, commit, name_of(config), identity(config)))
    return jobs


def _run_dirs(root: Path | None) -> dict[tuple, list[Path]]:
    """identity -> the run directories under root (not Hydra's copies, nor the worktrees' committed runs)."""
    found: dict[tuple, list[Path]] = {}
    for config in sorted(root.rglob(rundir.CONFIG)) if root is not None and root.is_dir() else []:
        d = config.parent
        if ".hydra" in d.parts or any(p.startswith(("src-", ".")) for p in d.relative_to(root).parts):
            continue  # Hydra's copies, the worktrees' committed runs and half-written copies
        try:
            found.setdefault(identity(rundir.migrate(rundir.read_config(d))), []).append(d)
        except (ValueError, KeyError, TypeError):
            continue  # not a run directory of this version
    return found


def states(jobs: list[Job], runs: Path, work: Path, parked: Path | None = None) -> list[tuple[Job, str, Path | None]]:
    """(job, state, run directory): done (committed), collect (finished under work), resume (interrupted: the
    directory with most generations), unpark (a parked copy under `parked` is further than any under work), new."""
    found, kept = _run_dirs(work), _run_dirs(parked)
    out = []
    for job in jobs:
        if (runs / job.experiment / job.name / rundir.SUMMARY).is_file():
            out.append((job, "done", runs / job.experiment / job.name))
            continue
        dirs, copies = found.get(job.identity, []), kept.get(job.identity, [])
        finished = [d for d in dirs if (d / rundir.SUMMARY).is_file()]
        if finished:
            out.append((job, "collect", finished[0]))
        elif dirs or copies:
            best = max([*dirs, *copies], key=parking.rows)  # the first of equals: work before parked
            out.append((job, "resume" if best in dirs else "unpark", best))
        else:
            out.append((job, "new", work / job.experiment / job.name))
    return out


def source(repo: Path, work: Path, commit: str) -> Path:
    """A worktree of `commit` under work/ (made once), so edits to the checkout never reach a running job."""
    sha = subprocess.run(["git", "-C", str(repo), "rev-parse", "--short=7", commit], capture_output=True,
                         text=True).stdout.strip()  # fmt: skip
    if not sha:
        raise SpecError(f"commit={commit!r} is not allowed: it is not a commit of {repo}")
    path = work / f"src-{sha}"
    if not path.is_dir():
        subprocess.run(["git", "-C", str(repo), "worktree", "add", "--detach", str(path), sha], check=True,
                       capture_output=True)  # fmt: skip
    return path


def sources(jobs: list[Job], repo: Path, work: Path) -> dict[str, Path | str]:
    """commit -> its worktree, each made once before any lane starts (or the one-line reason it cannot be)."""
    found: dict[str, Path | str] = {}
    for commit in dict.fromkeys(j.commit for j in jobs if j.commit is not None):
        try:
            found[commit] = source(repo, work, commit)
        except (SpecError, subprocess.CalledProcessError) as e:
            found[commit] = one_line(e)
    return found


@dataclasses.dataclass
class Queue:
    """What the lanes share: the jobs, where they go, the worktrees, the print lock and the running children."""

    tasks: queue.SimpleQueue
    runs: Path
    work: Path
    parked: Path
    code_of: dict
    lock: threading.Lock = dataclasses.field(default_factory=threading.Lock)
    stop: threading.Event = dataclasses.field(default_factory=threading.Event)
    children: set = dataclasses.field(default_factory=set)

    def say(self, line: str) -> None:
        with self.lock:
            print(f"{PROG}: {line}", flush=True)

    def terminate(self, signum=signal.SIGTERM, frame=None) -> None:
        """SIGTERM to the queue: no new job starts, and the running ones stop (after their last checkpoint)."""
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


def _lane(q: Queue) -> None:
    """One core's queue: take the next job the other lanes have not taken, until none is left or the queue stops."""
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
            job, state, run_dir = states([job], q.runs, q.work, q.parked)[0]  # as it stands now, not as planned
            if state != "done":
                _run_and_collect(job, state, run_dir, logs, q)


@contextlib.contextmanager
def _claim(work: Path, job: Job):
    """True while this process holds the job's lock file under work/locks/ (False: another queue holds it), so two
    queues on one --work never run, resume or collect the same job at once."""
    locks = work / "locks"
    locks.mkdir(parents=True, exist_ok=True)
    with open(locks / f"{job.experiment}_{job.name}.lock", "w") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            yield False
            return
        yield True  # the lock goes with the file's closing


def _run_and_collect(job: Job, state: str, run_dir: Path, logs: Path, q: Queue) -> None:
    """Run a new or interrupted job to its end (a one-worker run from its commit's worktree), then collect it and
    delete its parked copy."""
    if state == "unpark":
        run_dir = parking.unpark(run_dir, q.work / job.experiment / job.name)
        q.say(f"{job.experiment}/{job.name} unparked into {run_dir}")
        state = "resume"
    if state in ("new", "resume"):
        env = dict(os.environ)
        if job.commit is not None:  # the job's own code, apart from the checkout
            if isinstance(q.code_of[job.commit], str):
                q.say(f"{job.experiment}/{job.name} skipped: {q.code_of[job.commit]}")
                return
            env["PYTHONPATH"] = str(q.code_of[job.commit])
        cmd = job.command(run_dir) if state == "new" else [sys.executable, "-m", "cone_mj", f"resume={run_dir}"]
        with open(logs / f"{job.experiment}_{job.name}.log", "a") as log:
            code = _call(cmd, env, log, q)
        q.say(f"{job.experiment}/{job.name} ended with exit code {code}")
        if code != 0:
            return
    from cone_mj.experiment.campaign import collect

    with q.lock:
        try:
            written, skipped = collect([run_dir], q.runs / job.experiment)
        except (ValueError, OSError) as e:  # e.g. another run already committed under this name
            written, skipped = [], [f"{run_dir}: not collected: {one_line(e)}"]
        for line in [*map(str, written), *skipped]:
            print(f"{PROG}: collect {line}", flush=True)
    _drop_parked(job, q)


def _drop_parked(job: Job, q: Queue) -> None:
    """A committed job's parked copy is no longer needed: delete it (the person commits the deletion)."""
    copy = q.parked / job.experiment / job.name
    if copy.is_dir() and (q.runs / job.experiment / job.name / rundir.SUMMARY).is_file():
        shutil.rmtree(copy)
        q.say(f"{job.experiment}/{job.name}: its parked copy {copy} is deleted (commit the deletion)")


def _park(jobs: list[Job], runs: Path, work: Path, parked: Path) -> int:
    """Stop the queues on work, then copy every interrupted run into parked/ (to be committed)."""
    stopped = parking.stop_queues(work)
    if stopped:
        print(f"{PROG}: stopped the queue{'s' if len(stopped) > 1 else ''} {', '.join(map(str, stopped))}")
    lines = [parking.park(d, parked / job.experiment / job.name)
             for job, state, d in states(jobs, runs, work, parked) if state == "resume"]  # fmt: skip
    for line in lines or ["nothing to park: no interrupted run under --work"]:
        print(f"{PROG}: {line}")
    if any(line.startswith("parked ") for line in lines):
        print(f"{PROG}: commit them: git add {parked} && git commit -m 'campaign: unfinished runs parked'")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    p.add_argument("spec", help="the campaign's campaign.yaml (its runs/ folder sits beside it)")
    p.add_argument("--work", required=True, help="where the run directories, worktrees and logs go")
    p.add_argument("--lanes", type=int, default=2, help="queues run side by side, one core each (default 2)")
    p.add_argument("--dry-run", action="store_true", help="print each job's state and stop")
    p.add_argument("--park", action="store_true",
                   help="stop the queues on --work and copy their interrupted runs into parked/ beside runs/, to "
                        "commit; the next queue, on any machine, resumes them from there")  # fmt: skip
    args = p.parse_args(argv)
    try:
        if args.lanes < 1:
            raise SpecError(f"--lanes={args.lanes} is not allowed: it must be an integer >= 1")
        if args.park and args.dry_run:
            raise SpecError("--park and --dry-run are not allowed together: --dry-run shows what --park would keep")
        spec_path = Path(args.spec).resolve()
        runs, work = spec_path.parent / "runs", Path(args.work).resolve()
        parked = spec_path.parent / parking.FOLDER
        if work.exists() and not work.is_dir():
            raise SpecError(f"--work={args.work} is not allowed: it is a file, not a directory")
        jobs = expand(read_spec(spec_path))
    except SpecError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    if args.park:
        return _park(jobs, runs, work, parked)
    plan = states(jobs, runs, work, parked)
    for job, state, run_dir in plan:
        print(f"{state:8} {job.experiment}/{job.name}  {run_dir}")
    todo = [t for t in plan if t[1] != "done"]
    print(f"{PROG}: {len(plan) - len(todo)} of {len(plan)} done; {len(todo)} to collect, resume or run")
    if args.dry_run or not todo:
        return 0
    todo.sort(key=lambda t: ("collect", "resume", "unpark", "new").index(t[1]))  # stable: the spec's order within
    q = Queue(queue.SimpleQueue(), runs, work, parked, sources([t[0] for t in todo], spec_path.parent, work))
    for t in todo:
        q.tasks.put(t)  # one queue the lanes share: a lane that ends a short job takes the next one
    pid_file = parking.register(work)
    in_main = threading.current_thread() is threading.main_thread()  # signals reach only the main thread's handlers
    previous = signal.signal(signal.SIGTERM, q.terminate) if in_main else None
    threads = [threading.Thread(target=_lane, args=(q,)) for _ in range(min(args.lanes, len(todo)))]
    try:
        for t in threads:
            t.start()
        while any(t.is_alive() for t in threads):
            try:
                for t in threads:
                    t.join(timeout=0.5)
            except KeyboardInterrupt:  # Ctrl-C: the terminal's SIGINT reached the runs too (one process group)
                q.stop.set()
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)
        pid_file.unlink(missing_ok=True)
    if q.stop.is_set():
        print(f"{PROG}: stopped; the same command continues, and --park keeps the interrupted runs in the "
              f"repository (for another machine)")  # fmt: skip
        return 128 + signal.SIGTERM
    return 0


if __name__ == "__main__":
    sys.exit(main())
