"""A task: team composition, capture rule, epoch length, and its fitness (SPEC §3)."""

from __future__ import annotations

import dataclasses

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
        for name in ("idle_exclusion", "end_on_capture"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name}={getattr(self, name)!r} is not allowed: it must be True or False")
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
