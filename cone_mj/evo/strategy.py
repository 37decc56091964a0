"""The public ask/tell protocol every method implements, and `Strategy`: a method written in a few lines.

`ask()` gives teams (n, n_predators, controller_genes), `tell(fitness)` takes their fitness, `best_team` is
the team the method holds fittest and `state_dict()`/`load_state_dict()` resume it exactly. The built-in
methods implement it (cone_mj/evo/method.py); a `Strategy` subclass (an outside package's, docs/extending.md)
implements it and the registry runs it as a method like the built-ins (cone_mj/evo/strategy_method.py).
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

from cone_mj.core.seeds import method_rng, rng_from_json, rng_to_json
from cone_mj.evo.params import EvoParams


@runtime_checkable
class AskTell(Protocol):
    """What every method offers an outside loop: teams asked, their fitness told, its best team, its state."""

    def ask(self) -> np.ndarray:
        """Give the next teams to evaluate, (n, n_predators, controller_genes) floats."""

    def tell(self, fitness) -> None:
        """Take the fitness of the last ask()'s teams, in their order.

        Args:
            fitness (ArrayLike): team fitness (n,), per-predator fitness (n, n_predators), or an EvalResult.
        """

    @property
    def best_team(self) -> np.ndarray | None:
        """The team the method holds fittest, (n_predators, controller_genes); None before any."""

    def state_dict(self) -> dict[str, Any]:
        """Save the method's state as numpy arrays and JSON values (no pickle); it resumes from it exactly."""

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore a state_dict(), so the method goes on exactly where it was saved.

        Args:
            d: a state_dict() of the same method and parameters.
        """


@dataclasses.dataclass(frozen=True)
class StrategyParams(EvoParams):
    """A strategy's settings: EvoParams's, with one batch of the equal budget per generation (as CNE's).

    The keyword arguments are EvoParams's; credit is refused (a strategy is told each team's fitness).
    """

    refused: ClassVar[dict[str, str]] = {
        "credit": "a strategy is told each team's fitness, so there is one credit",
    }

    def population_for(self, scale: float = 1.0) -> int:
        """The teams asked per generation: every method's budget (CONE's evaluations per generation).

        Args:
            scale: protocol.population_scale, x the paper's populations.

        Returns:
            The teams per generation, in whole sub-populations and at least the elite.
        """
        return self._per_trials(self.budget(scale))

    @property
    def evaluations_per_generation(self) -> int:
        """The team evaluations one generation spends: trials x population_size."""
        return self.trials * self.population_size


class Strategy:
    """A method as ask/tell: override `ask()` and `tell(fitness)`; the runner does the rest.

    The runner does seeds, validation, records and checkpoints; `state_dict()` saves every array, number,
    string and Generator attribute by default. Set `name` (lower case) to register it.

    Args:
        params: the Params (StrategyParams or a subclass) the runner builds from the config.
        seed: the method's seed; `self.rng` (method_rng(seed)) is its one source of random numbers.
    """

    name: ClassVar[str] = ""  # the registry name, lower case ("" for an abstract base)
    order: ClassVar[int] = 100  # place in listings
    Params: ClassVar[type] = StrategyParams

    def __init__(self, params: StrategyParams, seed: int = 0):
        self.params, self.seed = params, int(seed)
        self.rng = method_rng(self.seed)  # the one source of random numbers: a seed gives one run
        self.best_team: np.ndarray | None = None  # None: the runner takes each generation's fittest team

    @property
    def team_shape(self) -> tuple[int, int]:
        """One team: (n_predators, controller_genes)."""
        return (self.params.n_predators, self.params.controller_genes)

    @property
    def batch_size(self) -> int:
        """The teams one generation asks for: the equal budget (the Params' population_size)."""
        return int(self.params.population_size)

    def ask(self) -> np.ndarray:
        """Give this generation's teams, (n, n_predators, controller_genes) floats (n = batch_size)."""
        raise NotImplementedError

    def tell(self, fitness: np.ndarray) -> None:
        """Take the team fitness of the last ask()'s teams.

        Args:
            fitness: the team fitness (n,), in the order the teams were asked.
        """
        raise NotImplementedError

    def state_dict(self) -> dict[str, Any]:
        """Save every attribute but params and seed: arrays copied, Generators as JSON text, the rest as is.

        Returns:
            The state, for load_state_dict().
        """
        out = {}
        for key, value in vars(self).items():
            if key in ("params", "seed"):
                continue
            if isinstance(value, np.random.Generator):
                out[key] = {"generator": rng_to_json(value)}
            elif isinstance(value, np.ndarray):
                out[key] = value.copy()
            elif isinstance(value, np.generic):
                out[key] = value.item()
            else:
                out[key] = value
        return out

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore the attributes of a `state_dict()`, Generators rebuilt from their JSON text.

        Args:
            d: a state_dict() of the same strategy.
        """
        for key, value in d.items():
            if isinstance(value, dict) and set(value) == {"generator"}:
                value = rng_from_json(value["generator"])
            setattr(self, key, value)


@dataclasses.dataclass
class FitnessResult:
    """Fitness told without an evaluator's result: per-predator fitness, no behaviour counts."""

    fitness: np.ndarray  # (n, n_predators)
    team_fitness: np.ndarray  # (n,)
    switches: np.ndarray
    possible: np.ndarray
    label_counts: np.ndarray
    labels: tuple = ("unlabelled",)
    iterations: int = 0

    @property
    def capture_fitness(self) -> np.ndarray:
        return self.team_fitness


def fitness_result(fitness, n_teams: int, n_predators: int) -> FitnessResult:
    """Team fitness (n,) or per-predator fitness (n, n_predators) of n asked teams as a result; one line
    naming the value otherwise."""
    arr = np.asarray(fitness)
    if arr.dtype.kind not in "fiu":
        raise ValueError(f"fitness of dtype {arr.dtype} is not allowed: give numbers")
    if arr.shape not in ((n_teams,), (n_teams, n_predators)):
        raise ValueError(
            f"fitness of shape {arr.shape} is not allowed: give ({n_teams},) or ({n_teams}, {n_predators}), "
            f"one value per team asked"
        )
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"fitness {arr[~np.isfinite(arr)][0]} is not allowed: every value must be finite")
    per = np.repeat(arr[:, None], n_predators, axis=1) if arr.ndim == 1 else arr
    zeros = np.zeros((n_teams, n_predators), np.int64)
    return FitnessResult(per, per.mean(axis=1), zeros, zeros.copy(), np.zeros((n_teams, n_predators, 1)))
