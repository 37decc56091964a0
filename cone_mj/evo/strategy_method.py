"""A `Strategy` run as a `Method`: its asked teams are the generation's one batch, its told fitness their team
fitness; the runner's seeds, validation, records and checkpoints are the built-ins' own."""

from __future__ import annotations

from functools import cache
from typing import ClassVar

import numpy as np

from cone_mj.evo.method import Method
from cone_mj.evo.operators import rank
from cone_mj.evo.specialization import specialization
from cone_mj.evo.strategy import Strategy, StrategyParams

STRATEGY_KEY = "strategy"  # state_dict: the strategy's values under this key, its arrays as "strategy.<name>"


class StrategyMethod(Method):
    """The Method face of a Strategy class (`strategy_cls`): one phase per generation, one population."""

    strategy_cls: ClassVar[type[Strategy]] = Strategy

    def __init__(self, params=None, *, seed: int = 0, **overrides):
        super().__init__(params, seed=seed, **overrides)
        self.strategy = self.strategy_cls(self.params, seed=self.seed)

    @property
    def n_populations(self) -> int:
        return 1

    def _genome_shape(self):
        return (0, self.params.n_predators * self.params.controller_genes)  # the asked teams fill it

    def _reset_generation(self) -> None:
        super()._reset_generation()
        self._asked = None  # this generation's teams (asked once; trials evaluate them again)

    def _request(self, phase):
        if phase > 0:
            return None
        if self._asked is None:
            self._asked = self._checked(self.strategy.ask())
            st, n = self.state, len(self._asked)
            st.genomes = self._asked.reshape(n, -1).copy()
            st.fitness = np.full(n, np.nan)
            st.switches, st.possible, st.label = (np.zeros(n, np.int64) for _ in range(3))
        return "teams", self._asked

    def _checked(self, teams) -> np.ndarray:
        """The strategy's asked teams as float64 (n, n_predators, genes), finite; one line otherwise."""
        arr, want = np.asarray(teams), (self.params.n_predators, self.params.controller_genes)
        if arr.dtype.kind != "f" or arr.ndim != 3 or arr.shape[1:] != want or not len(arr):
            raise ValueError(
                f"{self.name}: ask() gave teams of shape {arr.shape} and dtype {arr.dtype}; it must give "
                f"floats of shape (n, {want[0]}, {want[1]}), n >= 1"
            )
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{self.name}: ask() gave a team with a gene that is not finite")
        return np.ascontiguousarray(arr, dtype=np.float64)

    def _receive(self, phase, result):
        st = self.state
        st.fitness[:] = np.asarray(result.team_fitness)
        st.switches[:] = np.asarray(result.switches).sum(axis=1)
        st.possible[:] = np.asarray(result.possible).sum(axis=1)
        st.label[:] = np.argmax(np.asarray(result.label_counts).sum(axis=1), axis=-1)
        self.strategy.tell(st.fitness.copy())

    def _summarize(self):
        st, p = self.state, self.params
        best = int(rank(st.fitness)[0])
        held = self.strategy.best_team
        team = st.genomes[best].reshape(p.n_predators, p.controller_genes) if held is None else held
        return {
            "team": np.array(team, dtype=float),
            "best_fitness": float(st.fitness[best]),
            "pop_fitness": np.array([st.fitness[best]]),
            "pop_S": np.array([specialization(st.switches[best], st.possible[best])]),
            "pop_label": [int(st.label[best])],
        }

    def _breed(self, summary):
        return {}  # the strategy moved on in tell()

    def state_dict(self):
        d = super().state_dict()
        values = {}
        for key, value in self.strategy.state_dict().items():
            if isinstance(value, np.ndarray):
                d[f"{STRATEGY_KEY}.{key}"] = value
            else:
                values[key] = value
        d[STRATEGY_KEY] = values
        return d

    def load_state_dict(self, d):
        super().load_state_dict(d)
        prefix = f"{STRATEGY_KEY}."
        saved = dict(d[STRATEGY_KEY])
        saved.update({k[len(prefix) :]: v for k, v in d.items() if k.startswith(prefix)})
        self.strategy.load_state_dict(saved)


@cache
def as_method(cls: type[Strategy]) -> type[StrategyMethod]:
    """The Method class of a named Strategy class (its own Params class, so its name is its own)."""
    params = cls.Params
    if params is StrategyParams:  # the shared default: a subclass per strategy takes the strategy's name
        params = type(f"{cls.__name__}Params", (StrategyParams,), {"__module__": cls.__module__})
    attrs = {
        "name": cls.name,
        "order": cls.order,
        "Params": params,
        "strategy_cls": cls,
        "__doc__": cls.__doc__,
        "__module__": cls.__module__,
        "__qualname__": cls.__qualname__,
    }
    return type(cls.__name__, (StrategyMethod,), attrs)
