"""CMA-ES, separable (Ros & Hansen 2008), over the whole team, on the `cma` package (the es extra).

One genotype is a whole team: n_predators x controller_genes genes (3 x 144 = 432), reshaped (n, 144) for the
evaluator; the population is the equal budget, as CNE's. A cma ES is not an array, so the state keeps what
rebuilds it exactly (its start and every fitness vector told) and `load_state_dict` replays it. cma is
imported when the Params are built, never at module import (the registry imports this module in every
install). docs/algorithms.md, "CMA-ES".
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import ClassVar

import numpy as np

from cone_mj.core import checks
from cone_mj.core.optional import MissingDependency, needs
from cone_mj.core.seeds import rng_from_json, rng_to_json
from cone_mj.evo.method import Method
from cone_mj.evo.operators import rank
from cone_mj.evo.params import EvoParams
from cone_mj.evo.specialization import specialization
from cone_mj.evo.state import State

# cma's diagonal update warns when a coordinate of its evolution path or a step lies beyond ~7.4 sd
# ("elements of z2[k] are larger than 55"): a gene moving one way for many generations, normal for separable
# CMA-ES on this task (lab seed 3 warned 39 times from generation 23, its resume's replay included). It is
# cma's own diagnostic, nothing a user can act on, and it buried the progress lines, so this one message is
# silenced; nothing computed changes.
_CMA_Z2 = r"elements of z2\[k\] are larger than 55"
_NO_MUTATION = "CMA-ES samples its Gaussian (sigma0 sets the first step size): there is no burst mutation"


def _cma():
    """The cma package, imported on first use; without it one MissingDependency line naming the extra."""
    with needs("CMA-ES"):
        import cma
    return cma


@dataclasses.dataclass(frozen=True)
class CMAESParams(EvoParams):
    """CMA-ES settings: the shared ones (population_size: the equal budget, as CNE's) and the first step
    size."""

    sigma0: float = 0.5  # the first step size, in gene units (lab's initial genes are U[-1, 1])

    refused: ClassVar[dict[str, str]] = {
        "credit": "CMA-ES scores each genotype by its own team, so there is one credit",
        "mutation_p": _NO_MUTATION,
        "mutation_scale": _NO_MUTATION,
        "mutation_bound": _NO_MUTATION,
        "mutation_beyond": _NO_MUTATION,
        "keep_elite": "CMA-ES keeps no elite: its mean and covariance carry a generation to the next",
    }

    def __post_init__(self):
        super().__post_init__()
        checks.real("sigma0", self.sigma0, 0.0, self.gene_span, open_low=True, what="the gene range's width")
        try:
            _cma()
        except MissingDependency as e:  # a value the planner tells in one line, before anything is written
            raise ValueError(str(e)) from None

    def population_for(self, scale: float = 1.0) -> int:
        """One population of whole teams that spends the whole budget (CONE's evaluations, as CNE's)."""
        return self._per_trials(self.budget(scale))

    @property
    def evaluations_per_generation(self) -> int:
        return self.trials * self.population_size

    @property
    def team_genes(self) -> int:
        """Genes of one genotype: the whole team (n_predators x controller_genes)."""
        return self.n_predators * self.controller_genes


@dataclasses.dataclass
class CMAESState(State):
    """The shared state plus what rebuilds the ES exactly: its first mean, the Generator's state when it was
    built, and the team fitness of every generation told since (one row each)."""

    es_mean0: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0))
    es_rng0: str = ""
    es_fitness: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 0)))


class CMAES(Method):
    """Separable CMA-ES over the whole team (one genotype = every predator's controller), on cma."""

    name = "cmaes"
    order = 50
    Params = CMAESParams

    def _genome_shape(self):
        p = self.params
        return (p.population_size, p.n_predators, p.controller_genes)

    def _make_state(self, **fields) -> CMAESState:
        p, rng = self.params, fields["rng"]
        mean0 = rng.uniform(p.init_low, p.init_high, p.team_genes)
        empty = np.zeros((0, p.population_size))
        state = CMAESState(**fields, es_mean0=mean0, es_rng0=rng_to_json(rng), es_fitness=empty)
        self._start(state)
        return state

    def _start(self, state: CMAESState) -> None:
        """A new ES at the state's first mean, drawing from the state's Generator; its first population."""
        cma, p, rng = _cma(), self.params, state.rng
        opts = {
            "CMA_diagonal": True,  # separable: a diagonal covariance, linear time and memory in the genes
            # cumulative step-size adaptation at every team size (cma switches to TPA from 300 genes, whose
            # consistency check draws from numpy's global generator)
            "AdaptSigma": cma.sigma_adaptation.CMAAdaptSigmaCSA,
            "popsize": p.population_size,
            "bounds": [p.gene_low, p.gene_high],  # cma's BoundTransform: every team asked lies in the range
            "randn": lambda n, d: rng.standard_normal((n, d)),  # the only random numbers cma draws
            "seed": math.nan,  # cma then never seeds numpy's global generator
            "verbose": -9,
            "verb_disp": 0,
            "verb_log": 0,  # no outcmaes/ files
            "verb_time": False,
        }
        self._es = cma.CMAEvolutionStrategy(state.es_mean0.copy(), p.sigma0, opts)
        self._sample(state)

    def _sample(self, state: CMAESState) -> None:
        """The ES's next population as the genotypes to evaluate."""
        self._asked = self._es.ask()
        state.genomes = np.array(self._asked, dtype=float).reshape(self._genome_shape())

    def _tell(self, fitness: np.ndarray) -> None:
        """Tell the ES its population's fitness (negated: cma minimizes), without cma's z2 diagnostic."""
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=_CMA_Z2, category=UserWarning)
            self._es.tell(self._asked, (-np.asarray(fitness, dtype=float)).tolist())

    def _request(self, phase):
        if phase > 0:
            return None
        return "teams", self.state.genomes

    def _receive(self, phase, result):
        st = self.state
        st.fitness[:] = np.asarray(result.fitness)
        st.switches[:] = np.asarray(result.switches)
        st.possible[:] = np.asarray(result.possible)
        st.label[:] = np.argmax(np.asarray(result.label_counts), axis=-1)

    def _summarize(self):
        """The fittest team evaluated; per predator (one population each) its fitness, S and label."""
        st = self.state
        best = int(rank(st.fitness.mean(axis=1))[0])
        return {
            "team": st.genomes[best].copy(),
            "best_fitness": float(st.fitness[best].mean()),
            "pop_fitness": st.fitness[best].copy(),
            "pop_S": np.atleast_1d(specialization(st.switches[best], st.possible[best])),
            "pop_label": [int(x) for x in st.label[best]],
        }

    def _breed(self, summary):
        st = self.state
        fitness = st.fitness.mean(axis=1)  # each genotype's team fitness, what CMA-ES ranks
        self._tell(fitness)
        st.es_fitness = np.vstack([st.es_fitness, fitness[None]])
        self._sample(st)
        return {"cma_sigma": float(self._es.sigma)}

    def load_state_dict(self, d) -> None:
        """Restore the state, then rebuild the ES by replaying every generation's tell and ask from its start;
        the replay must reach the saved Generator and population exactly."""
        super().load_state_dict(d)
        st = self.state
        saved_rng, saved = rng_to_json(st.rng), st.genomes
        st.rng = rng_from_json(st.es_rng0)
        self._start(st)
        for fitness in st.es_fitness:
            self._tell(fitness)
            self._sample(st)
        if rng_to_json(st.rng) != saved_rng or not np.array_equal(st.genomes, saved):
            raise ValueError(
                f"the CMA-ES state does not replay to its saved population with cma {_cma().__version__}: "
                "resume it with the cma version it was saved with"
            )
