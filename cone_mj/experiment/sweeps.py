"""A sweep's jobs as the basic sweeper runs them, and continuing a sweep in its directory: the same sweep run
again into its hydra.sweep.dir skips its complete jobs and resumes its partial one; `cone-mj resume=<sweep
dir>` is that command (multirun.yaml holds the sweep's overrides)."""

from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

from cone_mj import rundir
from cone_mj.rundir.files import MULTIRUN

# change no result: a continued sweep may give them other values
FREE_KEYS = (
    "workers",
    "eval",
    "render",
    "logger",
)


def _key(override: str) -> str:
    return str(override).partition("=")[0].lstrip("+~")


def job_overrides(config) -> list[str]:
    """The sweep as the sweeper sees it: hydra.sweeper.params (e.g. an experiment preset's axes), each
    replaced by the command line's override of the same key, then the command line's others."""
    given = [str(o) for o in config.hydra.overrides.task]
    keys = {_key(o) for o in given}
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


def overrides_key(overrides) -> tuple[str, ...]:
    """A job's overrides in one canonical form (key=value, sorted): the same job however a sweeper spelled
    it."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parsed = OverridesParser.create().parse_overrides([str(o) for o in overrides])
    return tuple(sorted(f"{o.get_key_element()}={o.get_value_element_as_str()}" for o in parsed))


def _result_jobs(config) -> tuple[list[tuple[str, ...]], str]:
    """A sweep's jobs in order, without the overrides that change no result, and its job directories'
    pattern."""
    from omegaconf import OmegaConf

    overrides = job_overrides(config)
    jobs = sweep_jobs(overrides) or [overrides]
    kept = [tuple(k for k in overrides_key(j) if _key(k).split(".")[0] not in FREE_KEYS) for j in jobs]
    return kept, str(OmegaConf.to_container(config.hydra.sweep, resolve=False).get("subdir"))


def saved(sweep_dir: str | Path):
    """The config a sweep was started with (its multirun.yaml); ValueError (one line) when it is missing or
    damaged."""
    from omegaconf import OmegaConf

    path = Path(sweep_dir) / MULTIRUN
    try:
        config = OmegaConf.load(path)
        config.hydra.overrides.task, config.hydra.overrides.hydra  # noqa: B018 (both must be there)
    except Exception as e:
        raise ValueError(
            f"{path} is not a sweep's record ({type(e).__name__}): continue its jobs one by one "
            "with resume=<job dir>"
        ) from None
    return config


def same_sweep(sweep_dir: str | Path, config) -> bool:
    """True when `sweep_dir` holds a sweep of the same jobs in the same order (so the same job
    directories)."""
    if not is_sweep_dir(sweep_dir):
        return False
    try:
        return _result_jobs(saved(sweep_dir)) == _result_jobs(config)
    except Exception:  # a record this Hydra cannot read: another sweep
        return False


def is_sweep_dir(path: str | Path) -> bool:
    path = Path(path)
    return (path / MULTIRUN).is_file() and not (path / rundir.CONFIG).exists()


def hydra_quote(value) -> str:
    """`value` as one quoted string of Hydra's override grammar (any path: spaces, quotes, non-ASCII,
    `${`)."""
    text = re.sub(r"(\\*)'", lambda m: m.group(1) * 2 + "\\'", str(value))
    text = re.sub(r"(\\+)$", lambda m: m.group(1) * 2, text)
    return "'" + text.replace("${", "\\${") + "'"


def continue_argv(sweep_dir: str | Path, others: list[str]) -> list[str]:
    """The command line (without the program) that continues the sweep in `sweep_dir`: its own overrides,
    those of `others` (workers=, eval=, render=, logger=) replacing theirs, into the same directory."""
    config = saved(sweep_dir)
    bad = [o for o in others if _key(o).split(".")[0] not in FREE_KEYS]
    if bad:
        raise ValueError(
            f"{bad[0]} is not allowed with resume= of a sweep: its jobs keep their config; only "
            "workers=, eval=, render= and logger= may be given"
        )
    replaced = {_key(o).split(".")[0] for o in others}
    hydra = [str(o) for o in config.hydra.overrides.hydra if _key(o) not in ("hydra.sweep.dir", "hydra.mode")]
    task = [str(o) for o in config.hydra.overrides.task if _key(o).split(".")[0] not in replaced]
    dirs = [
        arg
        for s in config.hydra.runtime.get("config_sources") or []
        if s.get("provider") == "command-line"
        for arg in ("--config-dir", str(s.path))
    ]
    return ["-m", *dirs, *hydra, *task, *others, f"hydra.sweep.dir={hydra_quote(sweep_dir)}"]


def job_done(run_dir: Path, render: bool) -> dict | None:
    """The summary of a job that is complete (figures drawn when `render`), else None."""
    try:
        summary = json.loads((run_dir / rundir.SUMMARY).read_text())
    except (OSError, ValueError):
        return None
    complete = isinstance(summary, dict) and summary.get("complete") is True
    return summary if complete and (not render or summary.get("render") is not None) else None
