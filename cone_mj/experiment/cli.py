"""`cone-mj` / `python -m cone_mj`: the Hydra app (conf/ groups method, task, protocol, prey, eval).

Before Hydra's main runs (and creates a run directory) every job of the
command line is composed with Hydra's compose API and checked against the
schema: a bad override ends with one line `cone-mj: error: ...`, exit code 2,
and nothing written. `resume=runs/<dir>` continues a run in place without
Hydra's main (its config comes from the run's config.yaml).
"""

from __future__ import annotations

import re
import shutil
import sys
from pathlib import Path

PROG = "cone-mj"
CONFIG_NAME = "config"
# Hydra flags that only print something: handed to Hydra as they are
_PRINT_FLAGS = ("help", "hydra_help", "version", "shell_completion")
# overrides allowed next to resume= (they do not change results)
_RESUME_KEYS = re.compile(r"^(workers|eval(\..+)?)$")


class UsageError(ValueError):
    """A bad command line (one line)."""


def _error(message: str, code: int = 2) -> int:
    """Print one line `cone-mj: error: ...`; return the exit code (2: bad command line, 1: a run that failed)."""
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return code


# -- composing and validating ----------------------------------------------------------------
def _hydra_message(e: BaseException, override_list: list[str]) -> str:
    """One line for Hydra's and OmegaConf's (multi-line) composition errors."""
    from cone_mj.experiment.schema import GROUPS, one_line

    text = str(e)
    found = re.search(r"Could not find '([^']+)'", text)
    if found:
        path = found.group(1)
        group, _, option = path.rpartition("/")
        options = re.findall(r"^\t(\S+)$", text, flags=re.M)
        if group in GROUPS:
            options = list(GROUPS[group])
        allowed = f"choose one of {', '.join(options)}" if options else f"there is no config group {group!r}"
        if group.startswith("hydra/"):
            allowed += " (other launchers are plugins to install: see docs/scaling.md)"
        return f"{group}={option} is not allowed: {allowed}"
    found = re.search(r"Could not override '([^']+)'", text) or re.search(r"Key '([^']+)' not in", text)
    if found:
        return _unknown_key(found.group(1), override_list)
    cause = e.__cause__
    found = re.search(r"Error merging override (.+)", text)
    if found and cause is not None:
        key = getattr(cause, "full_key", None) or found.group(1).split("=")[0]
        reason = one_line(cause)
        found_type = re.match(r"^Value '.*' of type '\w+' could not be converted to (\w+)$", reason)
        if found_type:
            kind = {"Integer": "an integer", "Float": "a number", "Boolean": "true or false"}
            reason = f"it must be {kind.get(found_type.group(1), found_type.group(1))}"
        reason = re.sub(r"^Value '(.*)' is not a valid bool \(type \w+\)$", "it must be true or false", reason)
        reason = re.sub(r"^field '(.+)' is not Optional$", "it must not be null", reason)
        return f"{found.group(1)} is not allowed: {reason}" if key else one_line(cause)
    if "Ambiguous value for argument" in text:
        found = re.search(r"argument '([^']+)'", text)
        return f"{found.group(1) if found else 'a value'} is a list: sweep it with -m (or write key=[a,b] / quote it)"
    return one_line(e)


def _allowed_keys(path: str) -> list[str] | None:
    """Keys the schema allows under dotted `path` ('' = top level), or None when the path is free-form."""
    import dataclasses

    from cone_mj.experiment.schema import Config

    node = Config
    for part in [p for p in path.split(".") if p]:
        fields = {f.name: f for f in dataclasses.fields(node)}
        if part not in fields:
            return []
        f = fields[part]
        if f.default_factory is dataclasses.MISSING or not dataclasses.is_dataclass(f.default_factory):
            return None
        node = f.default_factory
    return [f.name for f in dataclasses.fields(node)]


def _unknown_key(key: str, override_list: list[str]) -> str:
    key = key.lstrip("+~")
    parent, _, leaf = key.rpartition(".")
    allowed = _allowed_keys(parent)
    given = next((o for o in override_list if o.lstrip("+~").split("=")[0] == key), None)
    if allowed is None:  # method.params / task.options: a new entry needs +
        value = given.split("=", 1)[1] if given and "=" in given else "VALUE"
        return f"{key} is not set: add a new entry with +{key}={value}"
    where = f"of {parent} " if parent else ""
    import difflib

    close = difflib.get_close_matches(leaf, allowed, n=1)
    hint = f" (did you mean {(parent + '.') if parent else ''}{close[0]}?)" if close else ""
    return f"unknown key {key}{hint}: the keys {where}are {', '.join(allowed)}"


def compose(overrides: list[str]):
    """The composed config (DictConfig) of one job; UsageError (one line) when it cannot be composed."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from cone_mj.core.paths import conf_dir
    from cone_mj.experiment.schema import register

    register()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(conf_dir()), version_base="1.3", job_name="cone_mj"):
            return hydra_compose(CONFIG_NAME, overrides=list(overrides))
    except Exception as e:
        raise UsageError(_hydra_message(e, list(overrides))) from None
    finally:
        GlobalHydra.instance().clear()


def validate(overrides: list[str]):
    """Compose one job and check it against the schema; returns (DictConfig, Plan)."""
    from cone_mj.experiment.schema import ConfigError, plan

    cfg = compose(overrides)
    try:
        return cfg, plan(cfg)
    except ConfigError as e:
        raise UsageError(_rewrite_schema_error(str(e), overrides)) from None


def _rewrite_schema_error(message: str, overrides: list[str]) -> str:
    found = re.search(r"Key '([^']+)' not in '(\w+)'", message)
    if found:
        return _unknown_key(found.group(1), overrides)
    return message


def _parse(overrides: list[str]):
    from hydra.core.override_parser.overrides_parser import OverridesParser

    try:
        return OverridesParser.create().parse_overrides(overrides)
    except Exception as e:
        from cone_mj.experiment.schema import one_line

        raise UsageError(f"cannot read the overrides: {one_line(e)}") from None


def expand(overrides: list[str], multirun: bool) -> list[list[str]]:
    """The override list of every job (one job without -m)."""
    parsed = _parse(overrides)
    if not multirun:
        return [list(overrides)]
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper

    try:
        batches = BasicSweeper.split_arguments(parsed, max_batch_size=None)
    except Exception as e:
        from cone_mj.experiment.schema import one_line

        raise UsageError(one_line(e)) from None
    return [job for batch in batches for job in batch]


def _override_value(overrides: list[str], key: str) -> str | None:
    for o in overrides:
        k, sep, v = o.partition("=")
        if sep and k.lstrip("+~") == key:
            return v
    return None


# -- the Hydra app ----------------------------------------------------------------------------
def _job(cfg) -> None:
    """Hydra's task function: one run in Hydra's output directory."""
    from hydra.core.hydra_config import HydraConfig

    from cone_mj.experiment import rundir
    from cone_mj.experiment.run import RunError, format_summary, run_experiment
    from cone_mj.experiment.schema import ConfigError, plan

    hc = HydraConfig.get()
    run_dir = Path(hc.runtime.output_dir)
    if str(hc.mode) == "RunMode.MULTIRUN":
        print(f"{PROG}: job {hc.job.num}: {' '.join(hc.overrides.task)}", flush=True)
    try:
        p = plan(cfg)
        if rundir.holds_run(run_dir):
            raise ConfigError(f"run directory {run_dir} already holds a run; continue it with resume={run_dir}")
    except ConfigError as e:
        rundir.remove_if_empty_run(run_dir)
        raise SystemExit(_error(str(e))) from None
    try:
        summary = run_experiment(p, run_dir)
    except RunError as e:
        rundir.remove_if_empty_run(run_dir)
        raise SystemExit(_error(str(e), 1)) from None
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted; continue with: {PROG} resume={run_dir}", file=sys.stderr)
        raise SystemExit(130) from None
    print(format_summary(summary), flush=True)


def _hydra(argv: list[str]) -> int:
    """Run the Hydra app with this command line (Hydra reads sys.argv)."""
    import hydra

    from cone_mj.core.paths import conf_dir
    from cone_mj.experiment.schema import register

    register()
    app = hydra.main(config_path=str(conf_dir()), config_name=CONFIG_NAME, version_base="1.3")(_job)
    saved = sys.argv
    sys.argv = [PROG, *argv]
    try:
        app()
    except SystemExit as e:  # --help, a job's one-line error, or Hydra's own report of a failure
        return e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    finally:
        sys.argv = saved
    return 0


# -- resume -----------------------------------------------------------------------------------
def resume(path: str, others: list[str]) -> int:
    from cone_mj.experiment import rundir
    from cone_mj.experiment.checkpoint import CheckpointError
    from cone_mj.experiment.run import RunError, format_summary, run_experiment
    from cone_mj.experiment.schema import ConfigError, plan, to_plain

    for o in others:
        key = o.partition("=")[0].lstrip("+~")
        if not _RESUME_KEYS.match(key):
            raise UsageError(
                f"{o} is not allowed with resume=: the run keeps its own config ({path}/config.yaml); "
                "only workers= and eval= may be given"
            )
    try:
        saved = rundir.read_config(path)
    except ValueError as e:
        raise UsageError(str(e)) from None
    if others:  # new evaluation settings: compose them on top of the run's evaluation backend
        backend = (saved.get("eval") or {}).get("backend", "local")
        given = [o for o in others if o.partition("=")[0] == "eval"]
        fresh = to_plain(compose(([] if given else [f"eval={backend}"]) + others))
        saved = {**saved, "eval": fresh["eval"], "workers": fresh["workers"]}
    saved["resume"] = str(path)
    try:
        p = plan(saved)
    except ConfigError as e:
        raise UsageError(f"{path}/config.yaml: {e}") from None
    try:
        summary = run_experiment(p, Path(path), resume=True)
    except (CheckpointError, ValueError) as e:
        raise UsageError(str(e)) from None
    except RunError as e:
        return _error(str(e), 1)
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted; continue with: {PROG} resume={path}", file=sys.stderr)
        return 130
    print(format_summary(summary), flush=True)
    return 0


# -- entry --------------------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> int:
    """`cone-mj [overrides]`: validate every job, then hand over to Hydra (or resume in place)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    flags = [a for a in argv if a in ("-m", "--multirun")]  # allowed anywhere, as in `cone-mj seed=1 -m method=a,b`
    argv = flags + [a for a in argv if a not in flags]
    from hydra._internal.utils import get_args_parser

    from cone_mj.experiment import rundir
    from cone_mj.experiment.schema import register

    register()
    try:
        args, unknown = get_args_parser().parse_known_args(argv)
    except SystemExit as e:  # argparse already printed its usage line
        return int(e.code or 2)
    if unknown:
        return _error(f"unknown option {unknown[0]}: see {PROG} --help")
    if any(getattr(args, flag, None) for flag in _PRINT_FLAGS):
        return _hydra(argv)
    overrides = list(args.overrides)
    try:
        path = _override_value(overrides, "resume")
        if path is not None and path not in ("null", ""):
            if args.multirun:
                raise UsageError("resume= continues one run: do not combine it with -m")
            if args.cfg or args.info:
                raise UsageError("resume= cannot be combined with --cfg or --info")
            _parse(overrides)
            return resume(path, [o for o in overrides if o.partition("=")[0].lstrip("+~") != "resume"])
        jobs = expand(overrides, args.multirun)
        plans = [validate(job) for job in jobs]
    except UsageError as e:
        return _error(str(e))
    if args.cfg or args.info:
        return _hydra(argv)
    extra: list[str] = []
    reserved, made = None, []
    if args.multirun:
        sweep_dir = _override_value(overrides, "hydra.sweep.dir")
        if sweep_dir is None:
            made = rundir.missing_parents(target := Path("runs") / "multirun" / rundir.stamp())
            reserved = rundir.reserve(target)
            extra.append(f"hydra.sweep.dir={_quote(reserved)}")
        print(f"{PROG}: a sweep of {len(jobs)} jobs in {sweep_dir or reserved}/", flush=True)
    else:
        given = _override_value(overrides, "hydra.run.dir")
        if given is not None:
            if rundir.holds_run(given) or (Path(given).exists() and not rundir.only_hydra_files(given)):
                return _error(f"hydra.run.dir={given} is not allowed: it exists and a new run never reuses a directory")
        else:
            cfg, p = plans[0]
            target = Path("runs") / f"{rundir.stamp()}_{p.label}_{p.config['protocol']['name']}_seed{p.seed}"
            made = rundir.missing_parents(target)
            reserved = rundir.reserve(target)
            extra.append(f"hydra.run.dir={_quote(reserved)}")
    try:
        return _hydra([*argv, *extra])
    finally:
        if reserved is not None and reserved.exists() and not args.multirun:
            rundir.remove_if_empty_run(reserved)
        elif reserved is not None and reserved.exists() and {q.name for q in reserved.iterdir()} <= {"multirun.yaml"}:
            shutil.rmtree(reserved)  # a sweep none of whose jobs got a run directory
        rundir.remove_empty(made)


def _quote(path: Path) -> str:
    text = str(path)
    if re.fullmatch(r"[\w./-]+", text):
        return text
    return "'" + text.replace("\\", "\\\\").replace("'", "\\'") + "'"
