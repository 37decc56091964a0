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

import itertools
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, open_dict, read_write

from cone_mj import rundir
from cone_mj.experiment import job
from cone_mj.experiment.errors import hydra_error
from cone_mj.experiment.plan import ConfigError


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


def _fresh_dir(config: DictConfig, key: str) -> tuple[Path, Path | None, tuple[Path, ...]]:
    """Reserve a new directory for `key` (hydra.run.dir or hydra.sweep.dir): (where, what was reserved, the parents
    created for it); one given on the command line must not hold anything yet (a new run never reuses a directory)."""
    given = _given(config, key)
    if given is not None:
        if rundir.holds_run(given) or (Path(given).exists() and not rundir.only_hydra_files(given)):
            raise ConfigError(f"{key}={given} is not allowed: it exists and a new run never reuses a directory")
        return Path(given), None, ()
    node = config.hydra
    for part in key.split(".")[1:]:
        node = node[part]
    target = Path(str(node))
    created = tuple(rundir.missing_parents(target))
    reserved = rundir.reserve(target)
    _set(config, key, str(reserved))
    return reserved, reserved, created


def job_overrides(config: DictConfig) -> list[str]:
    """The sweep as the sweeper sees it: hydra.sweeper.params (e.g. an experiment preset's axes), each replaced
    by the command line's override of the same key, then the command line's others."""
    given = [str(o) for o in config.hydra.overrides.task]
    keys = {o.partition("=")[0].lstrip("+~") for o in given}
    params = config.hydra.sweeper.get("params") or {}
    return [f"{k}={v}" for k, v in params.items() if str(k).lstrip("+~") not in keys] + given


def sweep_jobs(overrides: list[str]) -> list[list[str]] | None:
    """The override list of every job of a sweep of lists and ranges (as the basic sweeper runs them),
    or None when a sweep override is a search space (interval, tag) that only its sweeper can expand."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parsed = OverridesParser.create().parse_overrides(overrides)
    axes = []
    for o in parsed:
        if not o.is_sweep_override():
            axes.append([o.input_line])
        elif o.is_discrete_sweep():
            key = o.get_key_element()
            axes.append([f"{key}={v}" for v in o.sweep_string_iterator()])
        else:
            return None
    return [list(job) for job in itertools.product(*axes)]


class Refused(SystemExit):
    """A job refused before it started: Hydra turns a callback's Exception into a warning and goes on,
    so the refusal travels as a SystemExit (exit code 2) that carries the one-line message."""

    def __init__(self, message: str):
        super().__init__(2)
        self.message = message


def job_key(overrides) -> tuple[str, ...]:
    """A job's overrides in one canonical form (key=value, sorted): the same job however a sweeper spelled it."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parsed = OverridesParser.create().parse_overrides([str(o) for o in overrides])
    return tuple(sorted(f"{o.get_key_element()}={o.get_value_element_as_str()}" for o in parsed))


def plan(config: DictConfig):
    """Plan a job or refuse it (Refused, one line)."""
    try:
        return job.plan_job(config)
    except ConfigError as e:
        raise Refused(str(e)) from None


class ValidateJobs(Callback):
    """Plan every job before Hydra writes anything, give each run a directory of its own, and hand each job its
    Plan and what was reserved for it (removed again when no run starts)."""

    def __init__(self) -> None:
        self.plans: dict[tuple[str, ...], Any] = {}  # job_key -> Plan
        self.sweep: Path | None = None
        self.created: tuple[Path, ...] = ()

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        if config.get("resume") is not None:
            raise Refused("resume= continues a run in place: give it alone, e.g. cone-mj resume=runs/<dir>")
        planned = plan(config)
        try:
            _, _, self.created = _fresh_dir(config, "hydra.run.dir")
        except ConfigError as e:
            raise Refused(str(e)) from None
        self.plans = {job_key(config.hydra.overrides.task): planned}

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
            plans[job_key(overrides)] = plan(cfg)
        try:
            where, self.sweep, self.created = _fresh_dir(config, "hydra.sweep.dir")
        except ConfigError as e:
            raise Refused(str(e)) from None
        self.plans = plans
        count = f"{len(listed)} jobs" if listed is not None else "jobs chosen by the sweeper"
        print(f"cone-mj: a sweep of {count} in {where}/", flush=True)

    def on_job_start(self, config: DictConfig, *, task_function: Any = None, **kwargs: Any) -> None:
        if isinstance(task_function, job.Job):
            planned = self.plans.pop(job_key(config.hydra.overrides.task), None)
            task_function.ticket = job.Ticket(planned, self.sweep, self.created)
