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
    approach_weight: float = 0.0  # beyond the paper: + this x mean predator closeness to the prey per iteration

    def __post_init__(self):
        check_rule(self.rule, self.k)
        if isinstance(self.iterations, bool) or not isinstance(self.iterations, int) or self.iterations < 1:
            raise ValueError(f"iterations={self.iterations!r} is not allowed: it must be an integer >= 1")
        if not 0 < self.eps_fraction < 1:
            raise ValueError(f"eps_fraction={self.eps_fraction!r} is not allowed: it must lie in (0, 1)")
        w = self.approach_weight
        if isinstance(w, bool) or not isinstance(w, (int, float)) or not 0 <= w <= 1:
            raise ValueError(f"approach_weight={w!r} is not allowed: it must be a number in [0, 1] (0: the paper's fitness)")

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
        capture = float(self.iterations if self.end_on_capture else self.n_prey)
        return capture + self.approach_weight

    @property
    def min_reward(self) -> float:
        return -1.0 if self.idle_exclusion else 0.0


class Scorer:
    """Running fitness of B epochs: per-predator score, team score, end of epoch.

    Pursuit: +1 per captured prey per iteration (captured prey stay in play).
    end_on_capture: at the first capture at iteration t (0-based) the epoch ends
    and scores T - t - 1, the iterations remaining. Idle exclusion subtracts 1
    from a predator for each iteration it stayed stationary. The approach term
    (approach_weight > 0, beyond the paper) adds approach_weight x the mean
    over predators of their closeness to the nearest prey, every live iteration,
    to the team score; `team` stays the capture score alone.
    """

    def __init__(self, task: TaskSpec, n_sims: int):
        self.task = task
        self.team = np.zeros(n_sims)  # capture score, shared by the team
        self.approach = np.zeros(n_sims)  # approach term, shared by the team
        self.idle = np.zeros((n_sims, task.n_predators))  # stationary iterations per predator
        self.done = np.zeros(n_sims, dtype=bool)
        self.capture_time = np.full(n_sims, -1)

    def update(self, t: int, captured: np.ndarray, moved: np.ndarray, proximity: np.ndarray | None = None) -> np.ndarray:
        """Score iteration t; returns the per-predator reward (B, n_pred) of this iteration.

        proximity (B, n_pred) is needed when the task's approach_weight > 0.
        """
        task, live = self.task, ~self.done
        if task.end_on_capture:
            first = captured.any(axis=1) & live
            gain = np.where(first, float(task.iterations - t - 1), 0.0)
            self.capture_time[first] = t
        else:
            gain = np.where(live, captured.sum(axis=1).astype(float), 0.0)
        self.team += gain
        if task.approach_weight > 0:
            if proximity is None:
                raise ValueError("the task has approach_weight > 0: pass the predators' proximity to update()")
            near = np.where(live, task.approach_weight * np.asarray(proximity).mean(axis=1), 0.0)
            self.approach += near
            gain = gain + near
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
        team = self.team + self.approach
        if self.task.idle_exclusion:
            return team[:, None] - self.idle
        return np.repeat(team[:, None], self.task.n_predators, axis=1)
