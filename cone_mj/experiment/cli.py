"""`cone-mj` / `python -m cone_mj`: the Hydra app (conf/ groups method, task, protocol, prey, eval).

Hydra composes and runs every job itself (so --config-dir, search-path groups,
launchers and sweepers work); the `ValidateJobs` callback of conf/config.yaml
plans each job before Hydra writes anything and hands the Plan to the job
(`job.Job`, the task function), which runs it. Any bad value ends with one line
`cone-mj: error: ...`, exit code 2, and no run directory: Hydra's composition
errors are read from the exceptions' own fields (the group's options, the
key, the schema's type), never from their text. `resume=runs/<dir>` continues
a run in place without Hydra's main (its config comes from config.yaml), and
`resume=<sweep dir>` a sweep through it (its overrides come from multirun.yaml).
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from pathlib import Path

from cone_mj.core.checks import error_line
from cone_mj.experiment import config_dir, stopping
from cone_mj.experiment.errors import PROG, UsageError, hydra_error, override_value
from cone_mj.experiment.errors import report as _error

CONFIG_NAME = "config"
_MULTIRUN = ("-m", "--multirun")


def version_line() -> str:
    """cone_mj's version and the versions its results depend on."""
    import platform

    import mujoco
    import numpy

    from cone_mj import __version__

    return f"{PROG} {__version__} (mujoco {mujoco.__version__}, numpy {numpy.__version__}, python {platform.python_version()})"


def _check_not_a_sweep(overrides: list[str]) -> None:
    """Without -m a comma list is a mistake: say so in one line (Hydra's own message spans five)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import OverrideParseException

    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
    except OverrideParseException as e:
        raise UsageError(hydra_error(e, overrides)) from None
    for o in parsed:
        if o.is_sweep_override():
            raise UsageError(f"{o.input_line} is a list: sweep it with -m (or write key=[a,b] / quote it)")


# -- composing without running (tests, notebooks) ----------------------------------------------
_COMPOSE_LOCK = threading.Lock()  # Hydra's GlobalHydra is one per process: threads compose one at a time


def compose(overrides: list[str]):
    """The composed config (DictConfig) of one job (Hydra's compose API; threads take turns); UsageError otherwise."""
    with _COMPOSE_LOCK:
        return _compose(overrides)


def _compose(overrides: list[str]):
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
        raise UsageError(hydra_error(e, list(overrides))) from None
    finally:
        GlobalHydra.instance().clear()


def validate(overrides: list[str]):
    """Compose one job and plan it; returns (DictConfig, Plan), UsageError (one line) on a bad value."""
    from cone_mj.experiment.plan import ConfigError, plan

    _check_not_a_sweep(list(overrides))
    cfg = compose(overrides)
    try:
        return cfg, plan(cfg)
    except ConfigError as e:
        raise UsageError(str(e)) from None


# -- the Hydra app --------------------------------------------------------------------------------
def _hydra(argv: list[str]) -> int:
    """Run the Hydra app with this command line; Hydra's errors come back as exceptions, told in one line."""
    import hydra

    from cone_mj import rundir
    from cone_mj.core.paths import conf_dir
    from cone_mj.experiment import callbacks
    from cone_mj.experiment.callbacks import Refused
    from cone_mj.experiment.job import Job
    from cone_mj.experiment.schema import register

    register()
    app = hydra.main(config_path=str(conf_dir()), config_name=CONFIG_NAME, version_base="1.3")(Job())
    saved_argv, saved_env = sys.argv, os.environ.get("HYDRA_FULL_ERROR")
    sys.argv = [PROG, *argv]
    os.environ["HYDRA_FULL_ERROR"] = "1"  # Hydra raises instead of printing many lines (hydra.cc: debugging)
    rundir.forget_reservations()
    try:
        app()
    except Refused as e:  # the callback refused a job before anything was written
        return _error(e.message, e.code)
    except stopping.Stopped as e:  # an interrupted job, its line printed: what it wrote is kept
        return e.code
    except KeyboardInterrupt as e:  # between jobs of a sweep, or before a run began
        rundir.release_unused()
        sweep = [d for d in callbacks.SWEEP if (d / "multirun.yaml").is_file()]
        print("\n" + (stopping.continue_line(e, sweep[0]) if sweep else stopping.unstarted_line(e)), file=sys.stderr)
        return stopping.code(e)
    except SystemExit as e:  # --help, argparse's usage line, or a job's one-line error
        code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
        if code:  # a refused job on a launcher's worker process: its sweep directory holds no run
            rundir.release_unused()
        return code
    except Exception as e:
        from hydra.errors import HydraException

        rundir.release_unused()  # a sweep directory reserved for a sweeper or launcher that then failed
        if isinstance(e, OSError) and not isinstance(e, HydraException):  # Hydra's MissingConfigException is one
            return _error(_unwritable(e), 1)  # .hydra/ on a full disk or a read-only folder, before the job ran
        outside = not isinstance(e, HydraException) and _raised_outside_cone_mj(e)  # before hydra_error re-raises
        try:
            message = hydra_error(e, [a for a in argv if "=" in a])
        except Exception:  # not one of Hydra's composition errors: a plugin's, or a cone_mj bug (its traceback)
            if not outside:
                raise
            message = f"Hydra's sweeper or launcher failed: {type(e).__name__}: {error_line(e)}"
        return _error(message)
    finally:
        rundir.forget_reservations()
        rundir.release_all()
        callbacks.SWEEP.clear()
        sys.argv = saved_argv
        if saved_env is None:
            os.environ.pop("HYDRA_FULL_ERROR", None)
        else:
            os.environ["HYDRA_FULL_ERROR"] = saved_env
    return 0


def _raised_outside_cone_mj(e: BaseException) -> bool:
    """True when no cone_mj frame lies below this module's in `e`'s traceback: Hydra or one of its plugins (a
    sweeper's or launcher's setting) raised it, not a job (a cone_mj bug keeps its traceback)."""
    package = Path(__file__).resolve().parents[1]
    tb, ours = e.__traceback__, []
    while tb is not None:
        ours.append(package in Path(tb.tb_frame.f_code.co_filename).resolve().parents)
        tb = tb.tb_next
    return not any(ours[1:])


def _unwritable(e: OSError) -> str:
    """One line for a file Hydra could not write; the run directory it began is removed if it holds only Hydra's."""
    from cone_mj import rundir

    path = Path(e.filename) if e.filename else _hydra_file(e)
    begun = None if path is None or path.parent.name != ".hydra" else path.parent.parent
    if begun is not None and (not begun.exists() or rundir.remove_if_empty_run(begun)):  # or released as unused
        return f"cannot write {path}: {e.strerror or e}; nothing of the run was kept: fix that and start it again"
    return f"cannot write {path or 'a file'}: {e.strerror or e}"


def _hydra_file(e: OSError) -> Path | None:
    """The file Hydra was saving when `e` was raised (its _save_config(cfg, filename, output_dir) frame), if any."""
    tb, found = e.__traceback__, None
    while tb is not None:
        names = tb.tb_frame.f_locals
        if isinstance(names.get("filename"), str) and names.get("output_dir") is not None:
            found = Path(str(names["output_dir"])) / names["filename"]
        tb = tb.tb_next
    return found


# -- resume -------------------------------------------------------------------------------------
def resume(value: str, others: list[str]) -> int:
    """Continue the run (or the sweep) in the directory `resume=` names, with its own config."""
    from cone_mj import rundir
    from cone_mj.experiment import resuming, sweeps
    from cone_mj.experiment.plan import ConfigError, plan
    from cone_mj.experiment.schema import to_plain
    from cone_mj.rundir.config import migrate

    path = resuming.path_of(value)
    if sweeps.is_sweep_dir(path):
        return _hydra(_checked(sweeps.continue_argv, path, others))
    others, allowed = resuming.split(path, others)
    saved = _checked(lambda: migrate(rundir.read_config(path)))
    if others:  # new evaluation or render settings: compose them on top of the run's evaluation pool
        keys = {o.partition("=")[0].lstrip("+~").split(".")[0] for o in others}
        pool = (saved.get("eval") or {}).get("pool", "local")
        given = [o for o in others if o.partition("=")[0] == "eval"]
        fresh = to_plain(compose(([] if given else [f"eval={pool}"]) + others))
        if keys & {"eval", "workers"}:
            saved = {**saved, "eval": fresh["eval"], "workers": fresh["workers"]}
        if "render" in keys:
            saved = {**saved, "render": fresh["render"]}
        if "logger" in keys:  # mirrors for this resume: a logger given now gets the rows so far, then the rest
            saved = {**saved, "logger": fresh["logger"]}
    resuming.check_versions(path, allowed)
    saved["resume"] = str(path)
    try:
        p = plan(saved)
    except ConfigError as e:
        raise UsageError(f"{path}/config.yaml: {e}") from None
    return resuming.run(p, path)


def _checked(fn, *args):
    """fn(*args), its ValueError as a UsageError (one line)."""
    try:
        return fn(*args)
    except ValueError as e:
        raise UsageError(str(e)) from None


# -- entry ----------------------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> int:
    """`cone-mj [overrides]`: a run, a sweep (-m) or a resume; every bad value ends in one line."""
    if threading.current_thread() is not threading.main_thread():
        return _main(argv)
    previous = signal.signal(signal.SIGTERM, stopping.on_sigterm)
    try:
        return _main(argv)
    except KeyboardInterrupt as e:  # before a run or sweep began (one that began prints its own command)
        print(f"\n{stopping.unstarted_line(e)}", file=sys.stderr)
        return stopping.code(e)
    finally:
        signal.signal(signal.SIGTERM, previous)


def _main(argv: list[str] | None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--version" in argv:
        print(version_line())
        return 0
    flags = [a for a in argv if a in _MULTIRUN]  # allowed anywhere, as in `cone-mj seed=1 -m method=a,b`
    argv = flags + [a for a in argv if a not in flags]
    overrides = [a for a in argv if "=" in a and not a.startswith("-")]
    try:
        path = override_value(overrides, "resume")
        if path is not None and path != "null":
            if flags:
                raise UsageError("resume= continues one run: do not combine it with -m")
            if "--cfg" in argv or "-c" in argv or "--info" in argv or "-i" in argv:
                raise UsageError("resume= cannot be combined with --cfg or --info")
            others = [o for o in overrides if o.partition("=")[0].lstrip("+~") != "resume"]
            _check_not_a_sweep(others)  # the path is no override of Hydra's: any path a shell gives
            return resume(path, others)
        if not flags:
            _check_not_a_sweep(overrides)
        _checked(config_dir.check, argv)
        shows = [a for a in argv if a in ("--cfg", "-c", "--info", "-i", "--shell-completion", "-sc")]
        if shows and flags:
            raise UsageError(f"{shows[0]} shows one job: do not combine it with {flags[0]} (drop {flags[0]} to see a "
                             "job's config; a sweep's jobs are checked before the first one runs)")  # fmt: skip
        if ("--cfg" in argv or "-c" in argv) and not flags:
            validate(overrides + config_dir.search_path(argv))  # Hydra prints the config without running the job's checks
    except UsageError as e:
        return _error(str(e))
    return _hydra(argv)
