"""What an evaluator returns for a batch of teams (docs/interfaces.md).

A plain dataclass of numpy arrays: the world's evaluator fills it, the
neuro-evolution methods read fitness and behaviour summaries from it, and the
evaluation pool joins the pieces its workers return with `concatenate`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from cone_mj.tasks.behaviour import LABELS

_PER_TEAM = (
    "fitness",
    "team_fitness",
    "epoch_fitness",
    "switches",
    "possible",
    "label_counts",
    "capture_fitness",
)


@dataclasses.dataclass
class EvalResult:
    """Fitness and behaviour summaries of `n_teams` evaluated teams (one lifetime each)."""

    fitness: np.ndarray  # (n_teams, n_predators) per-predator fitness, mean over epochs
    team_fitness: np.ndarray  # (n_teams,) mean over predators of `fitness`
    epoch_fitness: np.ndarray  # (n_teams, n_epochs) team fitness of each epoch
    switches: np.ndarray  # (n_teams, n_predators) int, A: label changes in the lifetime
    possible: np.ndarray  # (n_teams, n_predators) int, N: iterations - 1 summed over epochs
    label_counts: np.ndarray  # (n_teams, n_predators, n_labels) int, iterations per label
    labels: tuple[str, ...] = LABELS
    iterations: int = 0  # robot-world iterations simulated (for speed reports)
    # (n_teams,) the paper's fitness alone (capture score, mean over epochs), without the approach term
    # and the idle penalty; None: the same as team_fitness (evaluators without such extras)
    capture_fitness: np.ndarray | None = None

    def __post_init__(self):
        self.labels = tuple(self.labels)
        if self.capture_fitness is None:
            self.capture_fitness = np.array(self.team_fitness, dtype=np.float64, copy=True)
        if np.ndim(self.fitness) != 2:
            raise ValueError(f"fitness must be (n_teams, n_predators), got shape {np.shape(self.fitness)}")
        n_teams, n_pred = np.shape(self.fitness)
        expected = {
            "team_fitness": (n_teams,),
            "switches": (n_teams, n_pred),
            "possible": (n_teams, n_pred),
            "label_counts": (n_teams, n_pred, len(self.labels)),
            "capture_fitness": (n_teams,),
        }
        for name, shape in expected.items():
            if np.shape(getattr(self, name)) != shape:
                raise ValueError(f"{name} has shape {np.shape(getattr(self, name))}, expected {shape}")
        if np.ndim(self.epoch_fitness) != 2 or np.shape(self.epoch_fitness)[0] != n_teams:
            raise ValueError(
                f"epoch_fitness has shape {np.shape(self.epoch_fitness)}, expected ({n_teams}, n_epochs)"
            )

    @property
    def n_teams(self) -> int:
        return int(np.shape(self.fitness)[0])

    @property
    def n_predators(self) -> int:
        return int(np.shape(self.fitness)[1])

    def select(self, index) -> EvalResult:
        """The results of a subset of the teams (any numpy index along the team axis)."""
        index = np.atleast_1d(np.arange(self.n_teams)[index])
        return dataclasses.replace(self, **{k: np.asarray(getattr(self, k))[index] for k in _PER_TEAM})

    @staticmethod
    def concatenate(results: Sequence[EvalResult]) -> EvalResult:
        """Join results along the team axis (labels must agree; iterations add up)."""
        return concatenate(results)


def concatenate(results: Sequence[EvalResult]) -> EvalResult:
    """Join results along the team axis (labels must agree; iterations add up)."""
    results = list(results)
    if not results:
        raise ValueError("concatenate needs at least one EvalResult, got none")
    labels = results[0].labels
    for r in results[1:]:
        if r.labels != labels:
            raise ValueError(f"cannot concatenate results with labels {r.labels} and {labels}")
    joined = {k: np.concatenate([np.asarray(getattr(r, k)) for r in results], axis=0) for k in _PER_TEAM}
    return EvalResult(**joined, labels=labels, iterations=int(sum(int(r.iterations) for r in results)))
