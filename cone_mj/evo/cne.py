"""CNE, conventional neuro-evolution (Nitschke, Schut & Eiben 2012, Sects. 3.3.2, 3.3.4).

One population of complete controllers (hidden_units x neuron_genes genes,
default 6 x 24 = 144); the team is homogeneous: the genotype under evaluation
drives every predator. Elite x random elite one-point
crossover, children replace the population, burst mutation.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from cone_mj.evo.method import Method
from cone_mj.evo.operators import breed_within, rank
from cone_mj.evo.params import EvoParams
from cone_mj.evo.specialization import specialization


@dataclasses.dataclass(frozen=True)
class CNEParams(EvoParams):
    """CNE settings: EvoParams's, one population (population_size default 600, Table 3's total).

    The keyword arguments are EvoParams's; credit is refused (CNE has no partners).
    """

    refused: ClassVar[dict[str, str]] = {
        "credit": "CNE has no partners: each genotype is scored by its own homogeneous team, so there is one "
        "credit",
    }

    def population_for(self, scale: float = 1.0) -> int:
        """One population that spends the whole budget (Table 3's total, 600, plus CONE's elite teams).

        Args:
            scale: protocol.population_scale, x the paper's populations.

        Returns:
            The population size.
        """
        return self._per_trials(self.budget(scale))

    @property
    def evaluations_per_generation(self) -> int:
        """The team evaluations one generation spends: trials x population_size."""
        return self.trials * self.population_size


class CNE(Method):
    """Conventional neuro-evolution of one homogeneous team controller.

    Built as every Method: `CNE(CNEParams(...), seed=...)` or `CNE(seed=..., **CNEParams keywords)`.
    """

    name = "cne"
    order = 0
    Params = CNEParams

    @property
    def n_populations(self) -> int:
        """One population: the team is homogeneous."""
        return 1

    def _genome_shape(self):
        return (self.params.population_size, self.params.controller_genes)

    def _request(self, phase):
        if phase > 0:
            return None
        n = self.params.n_predators
        return "genotypes", np.repeat(self.state.genomes[:, None, :], n, axis=1)

    def _receive(self, phase, result):
        # The genotype played every predator: it gets the mean per-predator fitness
        # (= team fitness) and the pooled switch counts of all predators.
        st = self.state
        st.fitness[:] = np.asarray(result.fitness).mean(axis=1)
        st.switches[:] = np.asarray(result.switches).sum(axis=1)
        st.possible[:] = np.asarray(result.possible).sum(axis=1)
        st.label[:] = np.argmax(np.asarray(result.label_counts).sum(axis=1), axis=-1)

    def _summarize(self):
        st = self.state
        best = int(rank(st.fitness)[0])
        fitness = float(st.fitness[best])
        return {
            "team": np.repeat(st.genomes[best][None], self.params.n_predators, axis=0),
            "best_fitness": fitness,
            "pop_fitness": np.array([fitness]),
            "pop_S": np.array([specialization(st.switches[best], st.possible[best])]),
            "pop_label": [int(st.label[best])],
        }

    def _breed(self, summary):
        st, p = self.state, self.params
        children = breed_within(st.rng, st.genomes, st.fitness, p.n_elite, self.n_children)
        st.genomes = self._next_group(st.genomes, st.fitness, children)
        return {}
