"""A task: team composition, capture rule and epoch length (SPEC §3); its fitness is
cone_mj.tasks.fitness."""

from __future__ import annotations

import dataclasses

from cone_mj.core import checks
from cone_mj.world.capture import check_rule
from cone_mj.world.config import WorldConfig

APPROACH_RULES = ("kth", "closest_k")  # cone_mj.tasks.fitness.approach_term
MAX_ITERATIONS = (
    100_000  # iterations per epoch: 100 x the paper's 1,000 (2.8 h simulated); beyond, an epoch never ends
)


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
    approach_weight: float = (
        0.0  # beyond the paper: + this x the k-th closest predator's closeness to the prey per iteration
    )
    approach_rule: str = (
        "kth"  # kth: the k-th closest predator's closeness; closest_k: the mean of the k closest
    )

    def __post_init__(self):
        check_rule(self.rule, self.k)
        for name in ("idle_exclusion", "end_on_capture"):
            checks.boolean(name, getattr(self, name))
        checks.integer("iterations", self.iterations, 1, MAX_ITERATIONS)
        checks.real("eps_fraction", self.eps_fraction, 0.0, 1.0, open_low=True, open_high=True)
        checks.real("approach_weight", self.approach_weight, 0.0, 1.0, what="0: the paper's fitness alone")
        checks.choice("approach_rule", self.approach_rule, APPROACH_RULES)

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
