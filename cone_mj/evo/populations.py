"""`Populations`: what every Method does to its populations, between the batches it asks and tells.

The initial state, a batch's fitness and behaviour summaries assigned to the genotypes it evaluated (or their
mean over every participation, credit=participations), and a (sub-)population's next generation bred.
"""

from __future__ import annotations

import numpy as np

from cone_mj.evo.credit import assign_participations, participation_credit
from cone_mj.evo.operators import burst_mutate, rank
from cone_mj.evo.specialization import specialization
from cone_mj.evo.state import State


class Populations:
    """The population helpers Method's subclasses share; they read self.params and self.state."""

    def _initial_state(self, rng: np.random.Generator) -> State:
        p = self.params
        shape = self._genome_shape()
        genomes = rng.uniform(p.init_low, p.init_high, size=shape)
        team = np.zeros((p.n_predators, p.controller_genes))
        return self._make_state(
            generation=0,
            rng=rng,
            genomes=genomes,
            fitness=np.full(shape[:-1], np.nan),
            switches=np.zeros(shape[:-1], np.int64),
            possible=np.zeros(shape[:-1], np.int64),
            label=np.zeros(shape[:-1], np.int64),
            labels=(),
            total_evaluations=0,
            best_team=team,
            best_fitness=None,
            run_best_team=team.copy(),
            run_best_fitness=None,
            run_best_generation=-1,
            fitness_history=np.zeros((0, self.n_populations)),
            s_history=np.zeros((0, self.n_populations)),
        )

    def _make_state(self, **fields) -> State:
        return State(**fields)

    def _assign(self, index: tuple, result, teams, predators) -> None:
        """Genotypes at `index` take fitness and summaries of result[teams, predators]."""
        st = self.state
        st.fitness[index] = np.asarray(result.fitness)[teams, predators]
        st.switches[index] = np.asarray(result.switches)[teams, predators]
        st.possible[index] = np.asarray(result.possible)[teams, predators]
        st.label[index] = np.argmax(np.asarray(result.label_counts)[teams, predators], axis=-1)

    def _assign_participations(self, keys: np.ndarray, predators: np.ndarray) -> None:
        """credit=participations: each genotype takes the mean over every phase-0 team it took part in (keys
        (T, k) flat genotype indices over every trial; predators: the predator each plays);
        cone_mj.evo.credit."""
        assign_participations(
            self.state, participation_credit(keys, predators, self._phase0_result, self.state.fitness.size)
        )

    def _genotype_spec(self, index: tuple) -> tuple[float, int]:
        """(S, label index) of the evaluation that set the fitness of the genotype at `index`."""
        st = self.state
        return specialization(st.switches[index], st.possible[index]), int(st.label[index])

    def _label_name(self, i: int) -> str:
        labels = self.state.labels
        return str(labels[i]) if 0 <= i < len(labels) else str(i)

    def _next_group(self, genomes: np.ndarray, fitness: np.ndarray, children: np.ndarray) -> np.ndarray:
        """A (sub-)population's next generation: the kept elite (if keep_elite) then mutated children."""
        p = self.params
        children = burst_mutate(
            self.state.rng,
            children,
            p.mutation_p,
            p.mutation_scale,
            p.mutation_bound,
            p.mutation_beyond,
            p.gene_low,
            p.gene_high,
        )
        if not p.keep_elite:
            return children
        return np.concatenate([genomes[rank(fitness)[: p.n_elite]], children])
