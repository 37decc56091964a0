"""The run directory a `Problem(run_dir=..., algorithm=...)` writes as it goes (experiment/outside_run.py):
a metrics.csv row per evaluate(), the run's best team chosen as the built-ins choose theirs (the batch's best
team validated, the best validation score so far), and the checkpoint it resumes from (docs/extending.md).

Until the algorithm first calls `save_state`, every evaluate() is a resume point (the Problem's counters and
best team); from then on its last `save_state` is (the rows after it are dropped and written again).
"""

from __future__ import annotations

import json

import numpy as np

from cone_mj import rundir
from cone_mj.evaluate.pools.local import refuse_in_a_starting_worker
from cone_mj.experiment.outside_run import OutsideRun
from cone_mj.experiment.pool_choice import POOLS

USER, OWN = "user.", "problem."  # the checkpoint's keys: the algorithm's state, the Problem's best team


def checked_state(state) -> dict:
    """The algorithm's state: string keys to numpy arrays of numbers or JSON values (no pickle)."""
    if not isinstance(state, dict):
        raise ValueError(f"state of type {type(state).__name__} is not allowed: give a dict")
    out = {}
    for key, value in state.items():
        if not isinstance(key, str) or not key or "/" in key:
            raise ValueError(f"state key {key!r} is not allowed: give non-empty strings without '/'")
        if isinstance(value, np.ndarray):
            if value.dtype.kind not in "biufc":
                raise ValueError(
                    f"state[{key!r}] of dtype {value.dtype} is not allowed: arrays hold numbers or booleans"
                )
            out[key] = value
            continue
        try:
            json.dumps(value, allow_nan=True, default=_scalar)
        except (TypeError, ValueError):
            raise ValueError(
                f"state[{key!r}] of type {type(value).__name__} is not allowed: give numpy arrays or JSON "
                "values (numbers, strings, booleans, None, lists, dicts)"
            ) from None
        out[key] = value  # numpy scalars become Python's (rundir.checkpoint)
    return out


def _scalar(value):
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(type(value).__name__)


def open_run(run_dir, plan, algorithm: str | None, params, budget: int) -> ProblemRun | None:
    """The run directory's writer (None without run_dir); one line, nothing written, on a bad name."""
    if run_dir is None:
        if algorithm is not None or params is not None:
            raise ValueError(
                f"algorithm={algorithm!r} and params= are not allowed without run_dir=: they name the "
                "run directory's algorithm"
            )
        return None
    if algorithm is None:
        raise ValueError(
            "run_dir= needs algorithm=: the name the run is reported under (lower case, e.g. 'my-es')"
        )
    refuse_in_a_starting_worker()  # an unguarded script's worker: one line, not the parent's run's lock error
    return ProblemRun(run_dir, plan, algorithm, params, budget)


class ProblemRun:
    """A Problem's run directory: its counters, its best team so far and the algorithm's saved state."""

    def __init__(self, run_dir, plan, algorithm: str, params, budget: int):
        self.out = OutsideRun(run_dir, plan, algorithm, "problem", budget, params)
        self.plan = plan
        self.counters = {"evaluations": 0, "validation_evaluations": 0, "generation": 0}
        self.best_team, self.best_fitness, self.best_generation = None, None, -1
        self.state = None  # the algorithm's state of the checkpoint resumed from (load_state)
        self.saves_state = False  # the algorithm saves its state: its save_state calls are the resume points
        self.started = self.closed = False
        if self.out.run_dir.exists() and rundir.holds_run(self.out.run_dir):
            self.start()  # resume now: the counters are the run's before the first evaluate

    def start(self) -> None:
        """Write config.yaml and versions.json, or continue the run in the directory (once)."""
        if self.started:
            return
        if self.closed:
            raise ValueError(
                f"run directory {self.out.run_dir} was closed: continue it with a new Problem(run_dir=...)"
            )
        loaded = self.out.start(POOLS[self.plan.pool].packages)
        self.started = True
        if loaded is None:
            return
        state, fields = loaded
        own = fields["problem"]
        self.counters = {k: int(own[k]) for k in self.counters}
        self.best_fitness, self.best_generation = own["best_fitness"], int(own["best_generation"])
        self.best_team = state.get(OWN + "best_team")
        self.saves_state = bool(own["saves_state"])
        if self.saves_state:
            self.state = {k[len(USER) :]: v for k, v in state.items() if k.startswith(USER)}

    def record(self, teams, result, validation, counters: dict, seconds: float) -> None:
        """One evaluate(): its row, the run's best team updated by the candidate's score (its validation
        result, None with validation off: the batch's best fitness), a resume point unless the algorithm
        saves its state."""
        self.start()
        fitness = np.asarray(result.team_fitness, dtype=float)
        capture = np.asarray(result.capture_fitness, dtype=float)
        best = int(np.argmax(fitness))
        if validation is None:
            score, valid = float(fitness[best]), {}
        else:
            score = float(np.mean(validation.team_fitness))
            valid = {
                "validation_fitness": score,
                "validation_capture_fitness": float(np.mean(validation.capture_fitness)),
                "validation_evaluations": len(validation.team_fitness),
            }
        generation = counters["generation"]
        if self.best_fitness is None or score > self.best_fitness:  # as the built-ins (evo/method.advance)
            self.best_team, self.best_fitness = np.array(teams[best], dtype=float), score
            self.best_generation = generation
        self.counters = {**counters, "generation": generation + 1}
        self.out.record(
            {
                "generation": generation,
                "best_fitness": float(fitness[best]),
                "mean_fitness": float(fitness.mean()),
                "max_capture_fitness": float(capture.max()),
                "mean_capture_fitness": float(capture.mean()),
                **valid,
                "evaluations": len(fitness),
                "total_evaluations": counters["evaluations"],
                "iterations": int(result.iterations),
                "seconds": float(seconds),
                "run_best_fitness": self.best_fitness,
            }
        )
        if not self.saves_state:
            self._checkpoint({})

    def save_state(self, state) -> None:
        """The algorithm's state as the run's resume point (with the Problem's counters and best team)."""
        state = checked_state(state)
        self.start()
        self.saves_state = True
        self._checkpoint({USER + k: v for k, v in state.items()})

    def _checkpoint(self, state: dict) -> None:
        own = {
            **self.counters,
            "best_fitness": self.best_fitness,
            "best_generation": self.best_generation,
            "saves_state": self.saves_state,
        }
        if self.best_team is not None:
            state = {**state, OWN + "best_team": self.best_team}
        self.out.checkpoint(state, {"problem": own})

    def finish(self, test: dict) -> dict:
        """best_team.npz and summary.json with the best team's held-out `test`; the summary."""
        lifetimes = self.plan.params.validation_lifetimes
        chosen = f"validation on {lifetimes} lifetimes" if lifetimes else "the generation's own score"
        best = (self.best_fitness, self.best_generation, chosen)
        summary = self.out.finish(test, best_team=self.best_team, best=best)
        self.closed, self.started = True, False
        return summary

    def close(self) -> None:
        self.out.close()
        self.closed, self.started = self.started or self.closed, False
