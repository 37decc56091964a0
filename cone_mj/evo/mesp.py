"""MESP, multi-agent enforced sub-populations (Yong & Miikkulainen), as used by
Nitschke, Schut & Eiben (2012), Sects. 3.3.5 and 3.3.7.

n populations, each of u = 6 sub-populations of 24-gene neuron genotypes
(sub-population j evolves hidden neuron j). A genotype of population i,
sub-population j is evaluated as neuron j of predator i's controller, whose
other neurons are random genotypes of the other sub-populations of i, next to
n-1 controllers of random neurons of the other populations. Recombination only
inside sub-populations: elite x random elite, children replace it.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from cone_mj.evo.base import EvoParams, Method
from cone_mj.evo.genome import N_HIDDEN, NEURON_GENES, neurons_to_controller
from cone_mj.evo.operators import breed_within, rank


@dataclasses.dataclass(frozen=True)
class MESPParams(EvoParams):
    """MESP settings: population_size is per population (Table 3: 100), split into 6 sub-populations."""

    method: ClassVar[str] = "mesp"
    subpopulations: ClassVar[int] = N_HIDDEN


class MESP(Method):
    """Enforced sub-populations of neurons, one population per predator."""

    name = "mesp"
    Params = MESPParams

    def _genome_shape(self):
        p = self.params
        return (p.n_predators, N_HIDDEN, p.group_size, NEURON_GENES)

    def _controllers(self, idx: np.ndarray) -> np.ndarray:
        """Teams (T, n, 144) from neuron indices idx (T, n, 6) into each sub-population."""
        n = self.params.n_predators
        neurons = self.state.genomes[np.arange(n)[None, :, None], np.arange(N_HIDDEN)[None, None, :], idx]
        return neurons_to_controller(neurons)

    def _request(self, phase):
        if phase > 0:
            return None
        st, p = self.state, self.params
        n, m = p.n_predators, p.group_size
        # team t = (i * 6 + j) * m + r evaluates genotype r of sub-population j of population i
        t = np.arange(n * N_HIDDEN * m)
        idx = st.rng.integers(m, size=(len(t), n, N_HIDDEN))
        idx[t, t // (N_HIDDEN * m), (t // m) % N_HIDDEN] = t % m
        self._idx = idx
        return "genotypes", self._controllers(idx)

    def _receive(self, phase, result):
        m = self.params.group_size
        t = np.arange(len(self._idx))
        pop, sub = t // (N_HIDDEN * m), (t // m) % N_HIDDEN
        self._assign((pop, sub, t % m), result, t, pop)

    def _summarize(self):
        """Fittest controller of population i = the best genotype of each of its sub-populations.

        Its fitness is the utility (mean fitness of its neurons); S and label come
        from the evaluation of the population's single fittest genotype.
        """
        st, n = self.state, self.params.n_predators
        best = np.array([[rank(st.fitness[i, j])[0] for j in range(N_HIDDEN)] for i in range(n)])  # (n, 6)
        utility = np.take_along_axis(st.fitness, best[..., None], axis=2)[..., 0].mean(axis=1)
        specs = []
        for i in range(n):
            j = int(np.argmax(st.fitness[i, np.arange(N_HIDDEN), best[i]]))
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
        st, n = self.state, self.params.n_predators
        st.genomes = np.stack([
            np.stack([self._breed_subpopulation(i, j) for j in range(N_HIDDEN)]) for i in range(n)
        ])  # fmt: skip
        return {}
