"""The run directory of an algorithm from outside cone_mj (a Problem's user, a policy trained on the gym env):
the built-in runs' files (config.yaml, versions.json, metrics.csv, best_team.npz, summary.json, checkpoint/)
written by the rundir writers, so `cone-mj-report` reads it beside the built-ins (docs/extending.md).

config.yaml is the Problem's composed config with `method.name` the algorithm's, `method.params` its own
settings and a top-level `outside` block (kind, budget, its unit, the built-in whose budget it is). A run
resumes from its last `checkpoint()`: metrics rows written after it are dropped and written again.
"""

from __future__ import annotations

import json
import re
import time
from pathlib import Path

import numpy as np

from cone_mj import rundir
from cone_mj.analysis.identity import RESULT_KEYS
from cone_mj.core import messages, versions
from cone_mj.resolve.config_schema import OUTSIDE
from cone_mj.rundir import checkpoint, metrics
from cone_mj.rundir.best_team import write_team

KINDS = {"problem": "team evaluations", "policy": "environment steps"}  # kind -> its budget's unit
# the columns of a built-in's metrics.csv the report reads, in its order; a cell left out is empty
COLUMNS = tuple(
    "generation best_fitness mean_fitness max_capture_fitness mean_capture_fitness validation_fitness "
    "validation_capture_fitness validation_evaluations evaluations total_evaluations iterations seconds "
    "run_best_fitness elapsed".split()
)
# summary.json's `test`, as experiment/summary.team_test writes it
TEST_KEYS = tuple(
    "lifetimes fitness capture_fitness capture_fitness_sd lifetimes_with_capture capture_per_lifetime".split()
)
_NAME = re.compile(r"[a-z0-9][a-z0-9_.-]*")


def checked_algorithm(name) -> str:
    """An outside algorithm's name: lower case letters, digits, '_', '.', '-', and no built-in method's."""
    from cone_mj.evo.registry import method_names

    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(
            f"algorithm={name!r} is not allowed: give a lower-case name of letters, digits, '_', '.' or '-' "
            "(e.g. 'my-es')"
        )
    if name in method_names():
        raise ValueError(
            f"algorithm={name!r} is not allowed: it names a built-in method ({', '.join(method_names())}); "
            "give your algorithm's own name"
        )
    return name


def checked_params(params) -> dict:
    """The algorithm's settings as plain JSON data (method.params of config.yaml)."""
    try:
        if not isinstance(params, dict):
            raise TypeError(f"a {type(params).__name__}, not a dict")
        return json.loads(json.dumps(params, allow_nan=False, default=_json_scalar))
    except (TypeError, ValueError) as e:
        raise ValueError(f"params={params!r} is not allowed: give a dict of JSON values ({e})") from None


def _json_scalar(value):
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON")


def outside_config(config: dict, algorithm: str, kind: str, budget: int, params: dict) -> dict:
    """The config.yaml of an outside run: the Problem's `config` with the algorithm as its method and the
    `outside` block naming the built-in method (and its params) whose budget and settings it ran with."""
    if kind not in KINDS:
        raise ValueError(f"kind={kind!r} is not allowed: give one of {', '.join(KINDS)}")
    if isinstance(budget, bool) or not isinstance(budget, (int, np.integer)) or budget < 1:
        raise ValueError(f"budget={budget!r} is not allowed: give a whole number >= 1 of {KINDS[kind]}")
    method = config["method"]
    outside = {
        "kind": kind,
        "budget": int(budget),
        "budget_unit": KINDS[kind],
        "reference_method": method["name"],
        "reference_params": dict(method["params"]),
    }
    return {
        **config,
        "method": {**method, "name": checked_algorithm(algorithm), "params": checked_params(params)},
        "outside": outside,
    }


class OutsideRun:
    """One outside algorithm's run directory: `start()` it (new or resumed), `record(row)` each generation (or
    training iteration), `checkpoint(state, fields)` where it can resume, `finish(test, ...)` at the end."""

    def __init__(self, run_dir, plan, algorithm: str, kind: str, budget: int, params=None, columns=()):
        self.run_dir, self.plan = Path(run_dir), plan
        self.ck_dir = self.run_dir / rundir.CHECKPOINT
        self.config = outside_config(plan.config, algorithm, kind, budget, {} if params is None else params)
        self.algorithm, self.kind = self.config["method"]["name"], kind
        self.columns = list(COLUMNS) + [c for c in columns if c not in COLUMNS]
        self._metrics: metrics.MetricsFile | None = None
        self._last_row = ""
        self._started = time.perf_counter()
        self.elapsed_before = 0.0  # wall seconds of the segments before this one (resumed)
        self.segments = 1
        self.packages: tuple[str, ...] = ()  # extra packages recorded in versions.json (eval=warp's)

    def start(self, packages: tuple[str, ...] = ()) -> tuple[dict, dict] | None:
        """Take the directory (its lock) and write config.yaml and versions.json, or continue the run there:
        return its last checkpoint (state, fields), None when new. One line, nothing written, when it holds
        a finished run, another config, or files that do not fit."""
        path = self.run_dir
        if (path / rundir.SUMMARY).exists():
            raise ValueError(f"run directory {path} holds a finished run (summary.json): give a new run_dir")
        if rundir.holds_run(path) and not (path / rundir.CONFIG).exists():
            raise ValueError(
                f"run directory {path} holds files of a run but no config.yaml: give a new run_dir"
            )
        self.packages = tuple(packages)
        path.mkdir(parents=True, exist_ok=True)
        rundir.acquire(path)
        try:
            loaded = self._resume() if (path / rundir.CONFIG).exists() else None
            if self._metrics is None:
                if not (path / rundir.CONFIG).exists():
                    rundir.write_config(path, self.config)
                if not (path / rundir.VERSIONS).exists():
                    rundir.write_versions(path, packages)
                self._metrics = metrics.MetricsFile.create(path / rundir.METRICS, self.columns)
        except BaseException:
            rundir.release(path)
            raise
        return loaded

    def _resume(self) -> tuple[dict, dict] | None:
        """Check the existing files against this run and reopen metrics.csv at the last checkpoint."""
        path = self.run_dir
        saved = rundir.read_config(path)
        keys = (*RESULT_KEYS, OUTSIDE)  # not eval or workers: where it runs may change, as for a built-in
        diff = checkpoint.first_difference({k: saved.get(k) for k in keys}, {k: self.config[k] for k in keys})
        if diff:
            raise ValueError(f"run directory {path} holds another run: its config.yaml differs at {diff}")
        changed = rundir.version_changes(path)
        if changed:
            messages.warning(f"{path} was started with other versions ({', '.join(changed)}): it may differ")
        loaded = checkpoint.load(self.ck_dir)
        rows, last = (0, "") if loaded is None else (loaded[1]["metrics_rows"], loaded[1]["last_row"])
        if not (path / rundir.METRICS).exists() and rows == 0:
            return None
        self._metrics = _reopen(path / rundir.METRICS, self.columns, rows, last)
        self._last_row = last
        if loaded is not None:
            self.elapsed_before = float(loaded[1].get("elapsed", 0.0))
            self.segments = int(loaded[1].get("segments", 1)) + 1
        return loaded

    @property
    def elapsed(self) -> float:
        return self.elapsed_before + (time.perf_counter() - self._started)

    def record(self, row: dict) -> None:
        """Append one generation's row (keys of `columns`; a key left out is an empty cell; `elapsed` is
        filled in)."""
        extra = [k for k in row if k not in self.columns]
        if extra:
            raise ValueError(
                f"metrics row key {extra[0]!r} is not allowed: give the columns {', '.join(self.columns)}"
            )
        flat = {c: row.get(c) for c in self.columns}
        flat["elapsed"] = self.elapsed if flat["elapsed"] is None else flat["elapsed"]
        self._last_row = metrics.format_row(flat, self.columns)
        self._metrics.append(self._last_row)

    def checkpoint(self, state: dict, fields: dict) -> None:
        """Where the run resumes: `state` (numpy arrays and JSON values, no pickle) and the writer's JSON
        `fields`, at the metrics rows written so far."""
        runner = {
            **fields,
            "metrics_rows": self._metrics.rows,
            "last_row": self._last_row,
            "elapsed": self.elapsed,
            "segments": self.segments,
        }
        checkpoint.save(self.ck_dir, state, runner)

    def rows(self) -> list[dict]:
        """metrics.csv's rows so far, as numbers (an empty cell None, text as written)."""
        return [{k: _number(v) for k, v in r.items()} for r in metrics.read(self.run_dir / rundir.METRICS)]

    def finish(self, test: dict, *, best_team=None, best=None, files=None, fields=None) -> dict:
        """Write best_team.npz (`best_team` with `best` = (fitness, generation, chosen by)), the `files`
        (name -> bytes, e.g. a policy) and summary.json with the held-out `test` (summary.team_test's); the
        summary, after which the directory is released."""
        test = _checked_test(test)
        files = dict(files or {})
        for name in files:
            if Path(name).name != name or name in rundir.RUN_FILES or name.startswith("."):
                raise ValueError(f"file {name!r} is not allowed: give a plain file name of no run file")
        fitness, generation, chosen = best or (None, -1, "the algorithm's choice")
        if best_team is not None:
            p = self.plan
            write_team(self.run_dir, p, p.params, best_team, fitness, generation, self.algorithm)
        for name, data in files.items():
            rundir.atomic_write(self.run_dir / name, bytes(data))
        summary = self._summary(test, fitness, generation, chosen, best_team is not None, list(files))
        summary.update(fields or {})
        text = json.dumps(summary, indent=2, allow_nan=True) + "\n"
        rundir.atomic_write(self.run_dir / rundir.SUMMARY, text.encode())
        self.close()
        return summary

    def _summary(self, test, fitness, generation, chosen, has_team, files) -> dict:
        """summary.json's fields as a built-in run writes them (experiment/summary.finish), from the rows."""
        rows, plan, p = self.rows(), self.plan, self.plan.params
        spec, cfg = plan.task, self.config

        def col(name):
            return [r[name] for r in rows if r.get(name) is not None]

        return {
            "method": self.algorithm,
            "task": spec.name,
            "protocol": cfg["protocol"]["name"],
            "prey": cfg["prey"]["file"] or cfg["prey"]["name"],
            "seed": plan.seed,
            "idle_exclusion": bool(spec.idle_exclusion),
            "approach_weight": float(spec.approach_weight),
            "approach_rule": spec.approach_rule,
            "physics": spec.world.physics,
            "n_predators": p.n_predators,
            "generations": plan.generations,
            "generations_done": len(rows),
            "complete": True,  # the algorithm ended (its budget: `outside`, its spending: `evaluations`)
            "best_fitness": None if fitness is None else float(fitness),
            "best_generation": int(generation),
            "best_chosen_by": chosen,
            "first_best_fitness": (col("best_fitness") or [None])[0],
            "last_best_fitness": (col("best_fitness") or [None])[-1],
            "max_capture_fitness": max(col("max_capture_fitness"), default=None),
            "first_mean_capture_fitness": (col("mean_capture_fitness") or [None])[0],
            "last_mean_capture_fitness": (col("mean_capture_fitness") or [None])[-1],
            "test": test,
            "evaluations": int((col("total_evaluations") or [0])[-1]),
            "evaluations_per_generation": int(p.evaluations_per_generation),
            "validation_evaluations": int(sum(col("validation_evaluations"))),
            "iterations": int(sum(col("iterations"))),
            "wall_seconds": float(self.elapsed),
            "segments": self.segments,
            "outside": cfg["outside"],
            "run_dir": str(self.run_dir),
            "versions": versions.recorded(self.packages),
            "files": [rundir.CONFIG, rundir.VERSIONS, rundir.METRICS]
            + ([rundir.BEST_TEAM] if has_team else [])
            + [rundir.SUMMARY]
            + ([rundir.CHECKPOINT + "/"] if self.ck_dir.exists() else [])
            + files,
            "render": None,
        }

    def close(self) -> None:
        """Give the directory back (what is written stays; a later `start()` continues it)."""
        if self._metrics is not None:
            self._metrics = None
            rundir.release(self.run_dir)


def _reopen(path: Path, columns: list[str], rows: int, last_row: str) -> metrics.MetricsFile:
    """metrics.csv at the checkpoint's `rows`: rows written after it are cut (the run does them again), then
    rundir.metrics reopens it (a half line dropped, a row the checkpoint has appended)."""
    text = path.read_text() if path.exists() else ""
    lines = text[: text.rfind("\n") + 1].splitlines(keepends=True)
    if len(lines) > rows + 1:
        if rows and lines[rows] != last_row:
            raise ValueError(f"{path} differs from the checkpoint at row {rows} (foreign or damaged)")
        rundir.atomic_write(path, "".join(lines[: rows + 1]).encode())
    return metrics.MetricsFile.reopen(path, columns, rows, last_row)


def _checked_test(test) -> dict:
    if not isinstance(test, dict) or set(test) != set(TEST_KEYS):
        got = sorted(test) if isinstance(test, dict) else type(test).__name__
        raise ValueError(f"test {got} is not allowed: give summary.team_test's keys {', '.join(TEST_KEYS)}")
    return {k: test[k] for k in TEST_KEYS}


def _number(cell: str):
    if cell == "":
        return None
    for kind in (int, float):
        try:
            return kind(cell)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(cell, cell)
