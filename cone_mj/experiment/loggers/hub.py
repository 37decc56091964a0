"""The loggers of one run: started after config.yaml is written, fed each generation after its metrics row,
given the summary at the end; a logger that is missing, unreachable or raises is one warning line and is
dropped."""

from __future__ import annotations

import importlib
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

from cone_mj import rundir
from cone_mj.core import checks, messages
from cone_mj.core.checks import error_line
from cone_mj.experiment.loggers.values import params, scalars, test_scalars
from cone_mj.resolve.config_error import ConfigError
from cone_mj.resolve.config_error import check as check_key
from cone_mj.rundir import metrics

LOGGERS = ("csv", "tensorboard", "mlflow", "wandb")  # conf/logger/<name>.yaml; csv: the run directory alone
MIRRORS = ("tensorboard", "mlflow", "wandb")  # each the name of its module here and of the package it needs
STATE = "loggers.json"  # in the run directory: each logger's run id, so resume= continues the same logged run
WANDB_MODES = ("offline", "online", "disabled")
FILES = (rundir.BEST_TEAM, rundir.CURVES, rundir.VIDEO)  # the artifacts, where a logger has them


def check(data: dict) -> None:
    """The logger.* keys the schema's types do not cover (ConfigError, one line)."""
    lg = data["logger"]
    check_key("logger.wandb_mode", checks.choice, lg["wandb_mode"], WANDB_MODES)
    for key in ("tracking_uri", "experiment"):
        if lg[key] is not None and not str(lg[key]).strip():
            raise ConfigError(f"logger.{key}='' is not allowed: give a value or null")


def enabled(settings: dict) -> list[str]:
    return [name for name in MIRRORS if settings.get(name)]


def warn(line: str) -> None:
    messages.warning(line)


@dataclass
class Context:
    """What a logger is told about its run: the directory, the resolved config, names, and whether it
    resumes."""

    run_dir: Path
    config: dict
    resume: bool
    name: str  # the run directory's name
    group: str | None  # a sweep's directory (one MLflow experiment, one W&B group), None for a single run
    params: dict = field(default_factory=dict)  # the config as flat parameters


def sweep_of(run_dir: Path) -> str | None:
    """The sweep directory a job's run directory lies in (it holds multirun.yaml), as a name; None
    otherwise."""
    parent = run_dir.resolve().parent
    if not (parent / rundir.files.MULTIRUN).is_file():
        return None
    try:
        return str(parent.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(parent)


class Loggers:
    """The run's mirrors (name -> logger); `seconds[name]` is the time each spent on each generation."""

    def __init__(
        self, sinks: dict, run_dir: Path | None = None, state: dict | None = None, test_step: int = 0
    ):
        self.sinks, self.run_dir, self.state, self.test_step = sinks, run_dir, state or {}, test_step
        self.seconds: dict[str, list[float]] = {name: [] for name in sinks}

    def _call(self, name: str, what: str, fn, *args) -> bool:
        started = time.perf_counter()
        try:
            fn(*args)
            return True
        except Exception as e:
            warn(
                f"logger={name} failed ({what}): {error_line(e)}; it is off for the rest of this run "
                "(metrics.csv stays complete)"
            )
            sink = self.sinks.pop(name)
            try:
                sink.close(False)
            except Exception:
                pass
            return False
        finally:
            if what == "generation" and name in self.seconds:
                self.seconds[name].append(time.perf_counter() - started)

    def generation(self, flat: dict) -> None:
        """Mirror one metrics row (step = its generation)."""
        if not self.sinks:
            return
        step, values = int(flat["generation"]), scalars(flat)
        for name, sink in list(self.sinks.items()):
            if self._call(name, "generation", sink.log, step, values):
                self.state.setdefault(name, {})["step"] = step

    def catch_up(self, rows: list[dict]) -> None:
        """Log the rows of metrics.csv a logger does not hold yet (a resumed run, killed before it logged
        them)."""
        for name, sink in list(self.sinks.items()):
            last = sink.last_step()
            for row in rows:
                step = int(row["generation"])
                if (last is None or step > last) and not self._call(
                    name, "resume", sink.log, step, scalars(row)
                ):
                    break

    def finish(self, summary: dict) -> dict:
        """The held-out test (step = generations) and the files, once per logged run; then close; the
        summary."""
        files = [self.run_dir / f for f in FILES if self.run_dir is not None and (self.run_dir / f).is_file()]
        test = test_scalars(summary)
        for name, sink in list(self.sinks.items()):
            if self.state.get(name, {}).get("finished") or not summary.get("complete"):
                continue
            if self._call(name, "the end", sink.finish, test, self.test_step, files):
                self.state.setdefault(name, {})["finished"] = True
        self.close(bool(summary.get("complete")))
        return summary

    def close(self, complete: bool = False) -> None:
        for name, sink in list(self.sinks.items()):
            self._call(name, "close", sink.close, complete)
        self.sinks = {}
        self._save()

    def _save(self) -> None:
        if self.run_dir is None or not self.state:
            return
        try:
            rundir.atomic_write(self.run_dir / STATE, (json.dumps(self.state, indent=2) + "\n").encode())
        except OSError as e:
            warn(f"{STATE} not written: {error_line(e)} (a resumed run may open new logged runs)")


def _saved(run_dir: Path) -> dict:
    try:
        data = json.loads((run_dir / STATE).read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _open(name: str, settings: dict, ctx: Context, saved: dict):
    """One logger, or None after its one warning line (package missing, server unreachable, any failure)."""
    try:
        module = importlib.import_module(f"cone_mj.experiment.loggers.{name}")
        return module.open_logger(settings, ctx, saved)
    except ImportError as e:
        missing = (getattr(e, "name", None) or "").split(".")[0]
        if missing == name:
            warn(f"logger={name} needs {missing}: pip install 'cone_mj[{name}]'; the run goes on without it")
            return None
        warn(f"logger={name} did not start: {error_line(e)}; the run goes on without it")
    except Exception as e:
        warn(f"logger={name} did not start: {error_line(e)}; the run goes on without it")
    return None


def start(config: dict, run_dir: Path, resume: bool = False) -> Loggers:
    """The loggers `config['logger']` names, each continuing its logged run of `run_dir` when resuming (the
    ids of loggers.json) and holding every metrics.csv row so far."""
    settings = config.get("logger") or {}
    names = enabled(settings)
    if not names:
        return Loggers({})
    run_dir = Path(run_dir)
    saved = _saved(run_dir) if resume else {}
    ctx = Context(run_dir, config, resume, run_dir.resolve().name, sweep_of(run_dir), params(config))
    sinks, state = {}, {}
    for name in names:
        sink = _open(name, settings, ctx, saved.get(name, {}))
        if sink is not None:
            sinks[name] = sink
            state[name] = {**saved.get(name, {}), **sink.state()}
    hub = Loggers(sinks, run_dir, state, int(config["protocol"]["generations"]))
    hub._save()
    if resume and sinks and (run_dir / rundir.METRICS).exists():
        hub.catch_up(metrics.read(run_dir / rundir.METRICS))
    return hub
