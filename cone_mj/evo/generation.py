"""`Generation`: the bookkeeping of one generation in progress behind `Method`'s ask/tell.

The phase reached, the batch pending, the evaluations counted and timed, the fitness means and the candidate's
validation: what the generation's record reports beside the method's own fields. A fresh one per generation.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from cone_mj.evo.state import EvalRequest


@dataclasses.dataclass
class Generation:
    """Where one generation's ask/tell stands and what its evaluations counted so far."""

    phase: int = 0  # the evaluation phase the next ask_batch() builds
    pending: EvalRequest | None = None  # the batch asked and not yet told
    evaluated: bool = False  # every phase told: validate, then advance()
    summary: dict | None = None  # the method's _summarize(), once validation asked for it
    asked_at: float = 0.0
    evaluations: int = 0
    iterations: int = 0
    eval_seconds: float = 0.0
    mean_fitness: float = math.nan  # phase 0's mean team fitness
    mean_capture: float = math.nan  # phase 0's mean capture fitness (the task's own, without shaping terms)
    max_capture: float = math.nan  # best capture fitness over every phase
    validation: float | None = None  # the candidate team's mean validation fitness: its score
    validation_capture: float | None = None
    validation_evaluations: int = 0

    def asked(self, request: EvalRequest) -> EvalRequest:
        """`request` is the pending batch, timed from now."""
        self.pending = request
        self.asked_at = time.perf_counter()
        return request

    def count(self, result, n_predators: int) -> None:
        """The pending batch's EvalResult counted: evaluations, iterations, time and fitness."""
        req = self.pending
        if req is None:
            raise RuntimeError("tell_batch() without a pending ask_batch()")
        expected = (len(req.teams), n_predators)
        if np.shape(result.fitness) != expected:
            raise ValueError(f"result fitness has shape {np.shape(result.fitness)}, expected {expected}")
        self.eval_seconds += time.perf_counter() - self.asked_at
        self.iterations += int(result.iterations)
        self.evaluations += len(req.teams)
        capture = getattr(result, "capture_fitness", None)  # the task's own fitness, without shaping terms
        capture = result.team_fitness if capture is None else capture
        if self.phase == 0:
            self.mean_fitness = float(np.mean(result.team_fitness)) if len(req.teams) else float("nan")
            self.mean_capture = float(np.mean(capture)) if len(req.teams) else float("nan")
        if len(req.teams):
            top = float(np.max(capture))
            self.max_capture = top if math.isnan(self.max_capture) else max(self.max_capture, top)

    def told(self) -> None:
        """The pending batch is received: the next ask_batch() builds the next phase."""
        self.pending = None
        self.phase += 1

    def count_validation(self, result) -> None:
        """The candidate's validation EvalResult: its mean team fitness is its score."""
        self.validation = float(np.mean(result.team_fitness))
        capture = getattr(result, "capture_fitness", None)
        self.validation_capture = float(np.mean(result.team_fitness if capture is None else capture))
        self.validation_evaluations = len(np.asarray(result.team_fitness))

    def fitness_fields(self) -> dict:
        """The record's fitness means of the generation's evaluations."""
        return {
            "mean_fitness": self.mean_fitness,
            "max_capture_fitness": self.max_capture,
            "mean_capture_fitness": self.mean_capture,
        }

    def count_fields(self, total_evaluations: int) -> dict:
        """The record's validation, evaluation counts and speed (`total_evaluations`: over the run so far)."""
        return {
            "validation_fitness": self.validation,
            "validation_capture_fitness": self.validation_capture,
            "validation_evaluations": self.validation_evaluations,
            "evaluations": self.evaluations,
            "total_evaluations": total_evaluations,
            "iterations": self.iterations,
            "eval_seconds": self.eval_seconds,
            "evals_per_second": self.evaluations / self.eval_seconds
            if self.eval_seconds > 0
            else float("nan"),
        }
