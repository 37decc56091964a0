"""MESP, multi-agent enforced sub-populations (Yong & Miikkulainen), as used by
Nitschke, Schut & Eiben (2012), Sects. 3.3.5 and 3.3.7.

n populations, each of u = hidden_units sub-populations of L = neuron_genes
neuron genotypes (default 6 of 24 genes, the predator's net; the prey's is 5 of
10); sub-population j evolves hidden neuron j. A genotype of population i,
sub-population j is evaluated as neuron j of predator i's controller, whose
other neurons are random genotypes of the other sub-populations of i, next to
n-1 controllers of random neurons of the other populations. Recombination only
inside sub-populations: elite x random elite, children replace it.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from cone_mj.core import checks
from cone_mj.core.layout import neurons_to_controller
from cone_mj.evo.credit import CREDIT
from cone_mj.evo.method import Method
from cone_mj.evo.operators import breed_within, rank
from cone_mj.evo.params import EvoParams


@dataclasses.dataclass(frozen=True)
class MESPParams(EvoParams):
    """MESP settings: EvoParams's, population_size per population split into hidden_units sub-populations.

    Args:
        credit: how a genotype is scored: "focal" (the paper's text: its own evaluation's team) or
            "participations" (ESP's rule: the mean over every team it took part in; cone_mj.evo.credit).

    Raises:
        ValueError: a value outside its range (one line naming it).
    """

    neuron_subpopulations: ClassVar[bool] = True
    credit: str = "focal"

    def __post_init__(self):
        super().__post_init__()
        checks.choice("credit", self.credit, CREDIT)

    def population_for(self, scale: float = 1.0) -> int:
        """The genotypes per population that spend the budget without elite teams: budget / n (Sect. 3.8).

        Table 3's 100 per population would give MESP half of CONE's evaluations.

        Args:
            scale: protocol.population_scale, x the paper's populations.

        Returns:
            The population size.
        """
        return self._per_trials(self.budget(scale) / self.n_predators)


class MESP(Method):
    """Enforced sub-populations of neurons, one population per predator.

    Built as every Method: `MESP(MESPParams(...), seed=...)` or `MESP(seed=..., **MESPParams keywords)`.
    """

    name = "mesp"
    order = 2
    Params = MESPParams

    def _genome_shape(self):
        p = self.params
        return (p.n_predators, p.hidden_units, p.group_size, p.neuron_genes)

    def _controllers(self, idx: np.ndarray) -> np.ndarray:
        """Teams (T, n, u L) from neuron indices idx (T, n, u) into each sub-population."""
        p = self.params
        n, u = p.n_predators, p.hidden_units
        neurons = self.state.genomes[np.arange(n)[None, :, None], np.arange(u)[None, None, :], idx]
        return neurons_to_controller(neurons, u, p.neuron_genes)

    def _request(self, phase):
        if phase > 0:
            return None
        st, p = self.state, self.params
        n, u, m = p.n_predators, p.hidden_units, p.group_size
        # team t = (i * u + j) * m + r evaluates genotype r of sub-population j of population i
        t = np.arange(n * u * m)
        idx = st.rng.integers(m, size=(len(t), n, u))
        idx[t, t // (u * m), (t // m) % u] = t % m
        self._idx = idx
        self._participants.append(idx)
        return "genotypes", self._controllers(idx)

    def _receive(self, phase, result):
        p = self.params
        n, u, m = p.n_predators, p.hidden_units, p.group_size
        # genotype (i, j, r) in every team whose neuron j of predator i it is
        if p.credit == "participations":
            idx = np.concatenate(self._participants)  # (trials x T, n, u)
            keys = (np.arange(n)[:, None] * u + np.arange(u)[None, :]) * m + idx
            return self._assign_participations(
                keys.reshape(len(idx), n * u), np.repeat(np.arange(n), u)[None]
            )
        t = np.arange(len(self._idx))
        pop, sub = t // (u * m), (t // m) % u
        self._assign((pop, sub, t % m), result, t, pop)

    def _summarize(self):
        """Fittest controller of population i = the best genotype of each of its sub-populations.

        Its fitness is the utility (mean fitness of its neurons); S and label come
        from the evaluation of the population's single fittest genotype.
        """
        st, n, u = self.state, self.params.n_predators, self.params.hidden_units
        best = np.array([[rank(st.fitness[i, j])[0] for j in range(u)] for i in range(n)])  # (n, u)
        utility = np.take_along_axis(st.fitness, best[..., None], axis=2)[..., 0].mean(axis=1)
        specs = []
        for i in range(n):
            j = int(np.argmax(st.fitness[i, np.arange(u), best[i]]))
            specs.append(self._genotype_spec((i, j, int(best[i, j]))))
        return {
            "team": self._controllers(best[None])[0],
            "best_fitness": float(utility.mean()),
            "pop_fitness": utility,
            "pop_S": np.array([s for s, _ in specs]),
            "pop_label": [lab for _, lab in specs],
        }

    def _breed_subpopulation(self, i: int, j: int) -> np.ndarray:
        st = self.state
        g, f = st.genomes[i, j], st.fitness[i, j]
        return self._next_group(g, f, breed_within(st.rng, g, f, self.params.n_elite, self.n_children))

    def _breed(self, summary):
        st, n, u = self.state, self.params.n_predators, self.params.hidden_units
        st.genomes = np.stack(
            [np.stack([self._breed_subpopulation(i, j) for j in range(u)]) for i in range(n)]
        )
        return {}
