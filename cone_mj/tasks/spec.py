"""A task: team composition, capture rule, epoch length, and its fitness (SPEC §3)."""

from __future__ import annotations

import dataclasses

import numpy as np

from cone_mj.world.capture import check_rule
from cone_mj.world.config import WorldConfig


@dataclasses.dataclass(frozen=True)
class TaskSpec:
    """What one epoch asks of the predators and how it is scored."""

    name: str
    world: WorldConfig
    rule: str = "immobilized"  # collision | contact_k | immobilized
    k: int = 2  # predators that must touch the prey
    iterations: int = 1000  # T, iterations per epoch
    end_on_capture: bool = False  # validation tasks 1-2: the epoch ends at capture
    idle_exclusion: bool = False  # paper Sect. 4.7: -1 per predator per stationary iteration
    eps_fraction: float = 0.1  # immobile / idle: moved < this x top speed x iteration time

    def __post_init__(self):
        check_rule(self.rule, self.k)
        if isinstance(self.iterations, bool) or not isinstance(self.iterations, int) or self.iterations < 1:
            raise ValueError(f"iterations={self.iterations!r} is not allowed: it must be an integer >= 1")
        if not 0 < self.eps_fraction < 1:
            raise ValueError(f"eps_fraction={self.eps_fraction!r} is not allowed: it must lie in (0, 1)")

    @property
    def n_predators(self) -> int:
        return self.world.n_predators

    @property
    def n_prey(self) -> int:
        return self.world.n_prey

    @property
    def capture_eps(self) -> float:
        """A prey moving less than this (m) in an iteration counts as immobile."""
        return self.eps_fraction * self.world.prey_speed * self.world.iteration_time

    @property
    def idle_eps(self) -> float:
        """A predator moving less than this (m) in an iteration counts as stationary."""
        return self.eps_fraction * self.world.predator_speed * self.world.iteration_time

    @property
    def max_reward(self) -> float:
        """Largest reward one iteration can give (for the reward spec)."""
        return float(self.iterations if self.end_on_capture else self.n_prey)

    @property
    def min_reward(self) -> float:
        return -1.0 if self.idle_exclusion else 0.0


class Scorer:
    """Running fitness of B epochs: per-predator score, team score, end of epoch.

    Pursuit: +1 per captured prey per iteration (captured prey stay in play).
    end_on_capture: at the first capture at iteration t (0-based) the epoch ends
    and scores T - t - 1, the iterations remaining. Idle exclusion subtracts 1
    from a predator for each iteration it stayed stationary.
    """

    def __init__(self, task: TaskSpec, n_sims: int):
        self.task = task
        self.team = np.zeros(n_sims)  # capture score, shared by the team
        self.idle = np.zeros((n_sims, task.n_predators))  # stationary iterations per predator
        self.done = np.zeros(n_sims, dtype=bool)
        self.capture_time = np.full(n_sims, -1)

    def update(self, t: int, captured: np.ndarray, moved: np.ndarray) -> np.ndarray:
        """Score iteration t; returns the per-predator reward (B, n_pred) of this iteration."""
        task, live = self.task, ~self.done
        if task.end_on_capture:
            first = captured.any(axis=1) & live
            gain = np.where(first, float(task.iterations - t - 1), 0.0)
            self.capture_time[first] = t
        else:
            gain = np.where(live, captured.sum(axis=1).astype(float), 0.0)
        self.team += gain
        reward = np.repeat(gain[:, None], task.n_predators, axis=1)
        if task.idle_exclusion:
            still = (moved[:, : task.n_predators] < task.idle_eps) & live[:, None]
            self.idle += still
            reward = reward - still
        if task.end_on_capture:
            self.done |= captured.any(axis=1)
        if t + 1 >= task.iterations:
            self.done[:] = True
        return reward

    @property
    def per_predator(self) -> np.ndarray:
        """Fitness of each predator for the epoch so far, (B, n_pred)."""
        if self.task.idle_exclusion:
            return self.team[:, None] - self.idle
        return np.repeat(self.team[:, None], self.task.n_predators, axis=1)
