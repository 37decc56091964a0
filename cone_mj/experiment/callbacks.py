"""The Hydra callback that plans every job before anything is written (conf/config.yaml, hydra.callbacks).

`on_run_start` runs before Hydra creates the run directory: it plans the job
(a bad value raises Refused, one line) and reserves a fresh directory.
`on_multirun_start` runs before the sweeper: when every sweep override is a
list or range (the basic sweeper's kind), it composes and plans every job
first, so a bad value in the last job stops the sweep before the first runs;
sweepers with search spaces (optuna) have their jobs planned as they start.
`on_job_start` hands each job its Plan (a `job.Ticket`), so no job is planned twice.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, open_dict, read_write

from cone_mj import rundir
from cone_mj.experiment import job, sweeps
from cone_mj.experiment.errors import hydra_error
from cone_mj.experiment.plan import ConfigError
from cone_mj.experiment.sweeps import job_overrides, overrides_key, sweep_jobs

__all__ = ["BEGUN", "Begun", "Refused", "ValidateJobs", "overrides_key", "job_overrides", "sweep_jobs"]


@dataclass
class Begun:
    """What this process's Hydra command has begun, for the CLI's edge to tell: the sweep directory once
    chosen (what an interrupt continues), the .hydra/ directory Hydra writes a run's config into (what a
    failed write names), and whether a job started here (its exception is a cone_mj bug, not Hydra's)."""

    sweep: Path | None = None
    hydra_dir: Path | None = None
    job: bool = False

    def clear(self) -> None:
        self.sweep, self.hydra_dir, self.job = None, None, False


BEGUN = Begun()


def _given(config: DictConfig, key: str) -> str | None:
    """The value of `key` when the command line set it (hydra.overrides.hydra), else None."""
    for o in config.hydra.overrides.hydra:
        k, sep, v = str(o).partition("=")
        if sep and k.lstrip("+~") == key:
            return v
    return None


def _set(config: DictConfig, key: str, value: str) -> None:
    node = config.hydra
    *parents, leaf = key.split(".")[1:]
    for part in parents:
        node = node[part]
    with read_write(node), open_dict(node):
        node[leaf] = value


def _check_given(config: DictConfig, key: str, target: Path) -> None:
    """A directory given on the command line must not hold anything yet (a new run never reuses a directory),
    unless it holds the same sweep (which then continues); ConfigError otherwise."""
    if key == "hydra.sweep.dir" and sweeps.same_sweep(target, config):
        return
    if rundir.holds_run(target) or (target.exists() and not rundir.only_hydra_files(target)):
        other = (
            " (another sweep: continue that one with resume= of it)" if sweeps.is_sweep_dir(target) else ""
        )
        raise ConfigError(
            f"{key}={target} is not allowed: it exists and a new run never reuses a directory{other}"
        )


def _fresh_dir(config: DictConfig, key: str) -> tuple[Path, Path | None, tuple[Path, ...]]:
    """Reserve and lock a directory for `key` (hydra.run.dir or hydra.sweep.dir) before Hydra writes into it:
    (where, itself when this process made it, the parents created for it). Of several processes given one
    directory exactly one gets it; the others are refused (Refused, one line) and touch nothing of it."""
    node = config.hydra
    for part in key.split(".")[1:]:
        node = node[part]
    target = Path(str(node))
    created = tuple(rundir.missing_parents(target))
    if _given(config, key) is None:
        reserved = rundir.reserve(target)  # a directory of its own: no other process can hold it
        _set(config, key, str(reserved))
        rundir.acquire(reserved)
        return reserved, reserved, created
    try:
        _check_given(config, key, target)
        try:
            target.mkdir(parents=True)
        except FileExistsError:
            made = False
        else:
            made = True
        try:
            rundir.acquire(target)
        except rundir.Busy as e:
            raise Refused(str(e), 1) from None
        if made:
            rundir.register(target, list(created))
        else:
            _check_given(config, key, target)  # filled by another process before the lock was ours
    except ConfigError as e:
        raise Refused(str(e)) from None
    return target, target if made else None, created


class Refused(SystemExit):
    """A job refused before it started: Hydra turns a callback's Exception into a warning and goes on, so the
    refusal travels as a SystemExit (exit code 2, 1 for a directory in use) with the one-line message."""

    def __init__(self, message: str, code: int = 2):
        super().__init__(code)
        self.message = message


def plan(config: DictConfig):
    """Plan a job or refuse it (Refused, one line)."""
    try:
        return job.plan_job(config)
    except ConfigError as e:
        raise Refused(str(e)) from None


class ValidateJobs(Callback):
    """Plan every job before Hydra writes anything, give each run a directory of its own, and hand each job
    its Plan and what was reserved for it (removed again when no run starts)."""

    def __init__(self) -> None:
        self.plans: dict[tuple[str, ...], Any] = {}  # overrides_key -> Plan
        self.sweep: Path | None = None
        self.created: tuple[Path, ...] = ()

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        if config.get("resume") is not None:
            raise Refused("resume= continues a run in place: give it alone, e.g. cone-mj resume=runs/<dir>")
        planned = plan(config)
        where, _, self.created = _fresh_dir(config, "hydra.run.dir")
        subdir = config.hydra.output_subdir
        BEGUN.hydra_dir = where.absolute() / str(subdir) if subdir is not None else None
        self.plans = {overrides_key(config.hydra.overrides.task): planned}

    def on_multirun_start(self, config: DictConfig, config_name: str | None = None, **kwargs: Any) -> None:
        from hydra import compose

        listed = sweep_jobs(job_overrides(config))
        plans = {}
        for overrides in listed or []:
            try:
                cfg = compose(config_name=config_name, overrides=overrides)
            except Exception as e:  # Hydra would only warn about a callback's exception
                raise Refused(hydra_error(e, overrides)) from None
            if cfg.get("resume") is not None:
                raise Refused("resume= continues one run: do not combine it with -m")
            plans[overrides_key(overrides)] = plan(cfg)
        continued = sweeps.is_sweep_dir(Path(str(config.hydra.sweep.dir)))
        where, self.sweep, self.created = _fresh_dir(config, "hydra.sweep.dir")
        self.plans = plans
        BEGUN.sweep = where
        count = f"{len(listed)} jobs" if listed is not None else "jobs chosen by the sweeper"
        if continued:
            print(
                f"cone-mj: continuing the sweep of {count} in {where}/ (complete jobs are skipped)",
                flush=True,
            )
        else:
            print(f"cone-mj: a sweep of {count} in {where}/", flush=True)

    def on_job_start(self, config: DictConfig, *, task_function: Any = None, **kwargs: Any) -> None:
        BEGUN.job = True
        if isinstance(task_function, job.Job):
            planned = self.plans.pop(overrides_key(config.hydra.overrides.task), None)
            task_function.ticket = job.Ticket(planned, self.sweep, self.created)
