"""`cone-mj` / `python -m cone_mj`: the Hydra app (conf/ groups method, task, protocol, prey, eval).

Hydra's `hydra.main` reads the process's own command line (sys.argv, which cone-mj never rewrites) and
composes and runs every job itself (so --config-dir, search-path groups, launchers and sweepers work); the
`ValidateJobs` callback of conf/config.yaml plans each job before Hydra writes anything and hands the Plan to
the job (`job.Job`, the task function). Before Hydra starts, cone-mj settles its own words and the refusals
Hydra would give in many lines (`command.Command`, docs/architecture.md). Hydra raises its errors (its
HYDRA_FULL_ERROR=1, set for the program unless the user set it) and the edge here tells each in one line
`cone-mj: error: ...`, exit code 2, from the exception's own fields. `resume=runs/<dir>` continues a run in
place without Hydra's main; `resume=<sweep dir>` continues a sweep with the command line its multirun.yaml
recorded, in a child process (Hydra reads one command line per process).
"""

from __future__ import annotations

import os
import shlex
import signal
import sys
import threading
from pathlib import Path

from cone_mj.core import versions
from cone_mj.core.checks import error_line
from cone_mj.core.paths import CONFIG_NAME
from cone_mj.experiment import callbacks, config_dir, stopping
from cone_mj.experiment.command import MULTIRUN_FLAGS, SHOWS, Command
from cone_mj.experiment.errors import PROG, UsageError, hydra_error
from cone_mj.experiment.errors import report as _error
from cone_mj.rundir.files import HYDRA_DIR
from cone_mj.rundir.files import MULTIRUN as MULTIRUN_FILE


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


def compose(overrides: list[str], conf: Path | None = None):
    """The composed config of one job (Hydra's compose API; threads take turns), or UsageError; `conf`
    another checkout's conf/ (a campaign's pinned commit), else this one's."""
    with _COMPOSE_LOCK:
        return _compose(overrides, conf)


def _compose(overrides: list[str], conf: Path | None = None):
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from cone_mj.core.paths import conf_dir
    from cone_mj.experiment.schema import register

    register()
    GlobalHydra.instance().clear()
    try:
        where = str(conf_dir() if conf is None else conf)
        with initialize_config_dir(config_dir=where, version_base="1.3", job_name="cone_mj"):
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
def _hydra(command: Command) -> int:
    """Run the Hydra app on this process's command line; Hydra's errors come back as exceptions, each told in
    one line."""
    import hydra

    from cone_mj import rundir
    from cone_mj.core.paths import conf_dir
    from cone_mj.experiment.callbacks import Refused
    from cone_mj.experiment.job import Job
    from cone_mj.experiment.schema import register

    register()
    app = hydra.main(config_path=str(conf_dir()), config_name=CONFIG_NAME, version_base="1.3")(Job())
    rundir.forget_reservations()
    callbacks.BEGUN.clear()
    try:
        app()
    except Refused as e:  # the callback refused a job before anything was written
        return _error(e.message, e.code)
    except stopping.Stopped as e:  # an interrupted job, its line printed: what it wrote is kept
        return e.code
    except KeyboardInterrupt as e:  # between jobs of a sweep, or before a run began
        rundir.release_unused()
        sweep = callbacks.BEGUN.sweep
        began = sweep is not None and (sweep / MULTIRUN_FILE).is_file()
        print(
            "\n" + (stopping.continue_line(e, sweep) if began else stopping.unstarted_line(e)),
            file=sys.stderr,
        )
        return stopping.code(e)
    except SystemExit as e:  # --help, argparse's usage line, or a job's one-line error
        code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
        if code:  # a refused job on a launcher's worker process: its sweep directory holds no run
            rundir.release_unused()
        return code
    except Exception as e:
        rundir.release_unused()  # a sweep directory reserved for a sweeper or launcher that then failed
        return _failed(e, command)
    finally:
        rundir.forget_reservations()
        rundir.release_all()
        callbacks.BEGUN.clear()
    return 0


def _failed(e: Exception, command: Command) -> int:
    """The one line of an exception Hydra raised: a file it could not write, one of its composition errors
    (from the exception's fields), or its sweeper's or launcher's own failure. An exception after a job
    started in this process is a cone_mj bug: it keeps its traceback."""
    from hydra.errors import HydraException

    if isinstance(e, OSError) and not isinstance(e, HydraException):  # Hydra's MissingConfigException is one
        return _error(_unwritable(e), 1)  # .hydra/ on a full disk or a read-only folder, before the job ran
    try:
        return _error(hydra_error(e, command.overrides))
    except Exception:  # not one of Hydra's composition errors: a plugin's, or a cone_mj bug (its traceback)
        if callbacks.BEGUN.job:
            raise
        return _error(f"Hydra's sweeper or launcher failed: {type(e).__name__}: {error_line(e)}")


def _unwritable(e: OSError) -> str:
    """One line for a file Hydra could not write: the file when the error names it, else the directory Hydra
    was writing the run's config into (no public API says which file); the run directory it began is removed
    if it holds only Hydra's files."""
    from cone_mj import rundir

    began = callbacks.BEGUN
    path = Path(e.filename) if e.filename else began.hydra_dir
    hydra_dir = path.parent if e.filename else path
    begun = hydra_dir.parent if hydra_dir is not None and hydra_dir.name == HYDRA_DIR else None
    kept_nothing = begun is not None and (not begun.exists() or rundir.remove_if_empty_run(begun))
    if kept_nothing:  # removed here, or already released as unused
        kept = "nothing of the run was kept: fix that and start it again"
        return f"cannot write {path}: {e.strerror or e}; {kept}"
    where = path or (f"into {began.sweep}" if began.sweep is not None else "a file")
    return f"cannot write {where}: {e.strerror or e}"


# -- resume -------------------------------------------------------------------------------------
def resume(value: str, others: list[str]) -> int:
    """Continue the run (or the sweep) in the directory `resume=` names, with its own config."""
    from cone_mj import rundir
    from cone_mj.experiment import resuming, sweeps
    from cone_mj.experiment.plan import ConfigError, plan
    from cone_mj.resolve.config_schema import migrate, to_plain

    path = resuming.path_of(value)
    if sweeps.is_sweep_dir(path):
        return _child(_checked(sweeps.continue_argv, path, others))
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
        if "logger" in keys:  # mirrors for this resume: a logger given now gets the rows so far, then more
            saved = {**saved, "logger": fresh["logger"]}
    resuming.check_versions(path, allowed)
    saved["resume"] = str(path)
    try:
        p = plan(saved)
    except ConfigError as e:
        raise UsageError(f"{path}/config.yaml: {e}") from None
    return resuming.run(p, path)


def _child(argv: list[str]) -> int:
    """`cone-mj argv` in a child process sharing this one's terminal and output: Hydra reads one command line
    per process (a continued sweep's is the one its multirun.yaml recorded). The child has a process group of
    its own, so a signal reaches it once: this process passes Ctrl-C or SIGTERM on and waits for its line."""
    import subprocess

    sys.stdout.flush()
    sys.stderr.flush()
    child = subprocess.Popen([sys.executable, "-m", "cone_mj", *argv], process_group=0)
    while True:
        try:
            return child.wait()
        except KeyboardInterrupt as e:
            child.send_signal(signal.SIGTERM if isinstance(e, stopping.Terminated) else signal.SIGINT)


def _checked(fn, *args):
    """fn(*args), its ValueError as a UsageError (one line)."""
    try:
        return fn(*args)
    except ValueError as e:
        raise UsageError(str(e)) from None


# -- entry ----------------------------------------------------------------------------------------
def main() -> int:
    """`cone-mj [flags] [overrides]`, from this process's command line: a run, a sweep (-m) or a resume; every
    bad value ends in one line."""
    os.environ.setdefault("HYDRA_FULL_ERROR", "1")  # Hydra raises instead of printing many lines (hydra.cc)
    command = Command(tuple(sys.argv[1:]))
    if threading.current_thread() is not threading.main_thread():
        return _main(command)
    previous = signal.signal(signal.SIGTERM, stopping.on_sigterm)
    try:
        return _main(command)
    except KeyboardInterrupt as e:  # before a run or sweep began (one that began prints its own command)
        print(f"\n{stopping.unstarted_line(e)}", file=sys.stderr)
        return stopping.code(e)
    finally:
        signal.signal(signal.SIGTERM, previous)


def _main(command: Command) -> int:
    if command.flag(("--version",)):  # Hydra's own --version names Hydra's
        print(f"{PROG} {versions.line()}")
        return 0
    try:
        _before_hydra(command)
        path = command.value("resume")
        if path is not None and path != "null":  # the path is no override of Hydra's: any path a shell gives
            return resume(path, _without_resume(command.overrides))
    except UsageError as e:
        return _error(str(e))
    return _hydra(command)


def _before_hydra(command: Command) -> None:
    """The refusals settled before Hydra runs (UsageError, one line): resume= with Hydra's flags, a list
    without -m (Hydra's message spans five lines), --cfg or --info of a sweep (a traceback), a --config-dir
    that is missing or shadows a shipped option (Hydra would take the shipped one), a job's values before
    --cfg prints them (Hydra prints them unchecked), a flag between overrides (Hydra's usage text)."""
    overrides, multirun, shows = command.overrides, command.flag(MULTIRUN_FLAGS), command.flag(SHOWS)
    path = command.value("resume")
    if path is not None and path != "null":
        if multirun:
            raise UsageError("resume= continues one run: do not combine it with -m")
        if command.flag(("--cfg", "-c", "--info", "-i")):
            raise UsageError("resume= cannot be combined with --cfg or --info")
        _check_not_a_sweep(_without_resume(overrides))
        return
    if not multirun:
        _check_not_a_sweep(overrides)
    _checked(config_dir.check, command.config_dirs())
    if shows and multirun:
        raise UsageError(
            f"{shows} shows one job: do not combine it with {multirun} (drop {multirun} to see a "
            "job's config; a sweep's jobs are checked before the first one runs)"
        )
    if command.flag(("--cfg", "-c")) and not multirun:
        validate(overrides + config_dir.search_path(command.config_dirs()))
    between = command.flag_between_overrides()
    if between is not None:
        raise UsageError(
            f"{between} is not allowed between overrides (Hydra reads them as one run of words): give "
            f"the flags first, {PROG} {shlex.join(command.flags_first())}"
        )


def _without_resume(overrides: list[str]) -> list[str]:
    return [o for o in overrides if o.partition("=")[0].lstrip("+~") != "resume"]
