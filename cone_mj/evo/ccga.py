"""CCGA, the cooperative co-evolutionary GA (Potter & De Jong), as used by
Nitschke, Schut & Eiben (2012), Sects. 3.3.3, 3.3.6 and 3.7.

n populations of complete controllers (hidden_units x neuron_genes genes,
default 6 x 24 = 144). Each genotype of population i plays predator i next to
one random genotype of every other population; the team is the fittest
genotype of each population. Optionally (Sect. 3.7, on by default) elite
genotypes are re-evaluated next to random elites of the other populations, as
many teams as CONE's elite controller evaluation uses, so both spend the same
evaluations per generation. Recombination inside each population: elite x
random elite.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cone_mj.core import checks
from cone_mj.evo.credit import CREDIT
from cone_mj.evo.method import Method
from cone_mj.evo.operators import breed_within, n_elite, rank
from cone_mj.evo.params import EvoParams


@dataclasses.dataclass(frozen=True)
class CCGAParams(EvoParams):
    """CCGA settings: EvoParams's plus the Sect. 3.7 elite evaluation.

    Args:
        elite_evaluation: Sect. 3.7: re-evaluate elite genotypes next to random elites of the others.
        elite_evaluations: the elite teams per generation; None: CONE's count, floor(f * (P // u)).
        elite_evaluation_overwrites: the re-evaluation replaces the elite genotype's fitness.
        credit: how a genotype is scored: "focal" (the paper's text: its own evaluation's team) or
            "participations" (ESP's rule: the mean over every team it took part in; cone_mj.evo.credit).

    Raises:
        ValueError: a value outside its range, or more elite_evaluations than n_predators x the elite (one
            line naming it).
    """

    elite_evaluation: bool = True
    elite_evaluations: int | None = None
    elite_evaluation_overwrites: bool = True
    credit: str = "focal"

    def __post_init__(self):
        super().__post_init__()
        for name in ("elite_evaluation", "elite_evaluation_overwrites"):
            checks.boolean(name, getattr(self, name))
        checks.choice("credit", self.credit, CREDIT)
        if self.elite_evaluations is None:
            object.__setattr__(
                self,
                "elite_evaluations",
                n_elite(self.population_size // self.hidden_units, self.elite_fraction),
            )
        most = self.n_predators * self.n_elite
        checks.integer("elite_evaluations", self.elite_evaluations, 0)
        if self.elite_evaluations > most:
            raise checks.CheckError(
                "elite_evaluations", self.elite_evaluations, f"at most n_predators x elite = {most}"
            )

    @property
    def evaluations_per_generation(self) -> int:
        """The team evaluations one generation spends: EvoParams's plus the elite teams."""
        return super().evaluations_per_generation + (self.elite_evaluations if self.elite_evaluation else 0)


class CCGA(Method):
    """Cooperative co-evolution of n complete controllers, one population per predator.

    Built as every Method: `CCGA(CCGAParams(...), seed=...)` or `CCGA(seed=..., **CCGAParams keywords)`.
    """

    name = "ccga"
    order = 1
    Params = CCGAParams

    def _genome_shape(self):
        p = self.params
        return (p.n_predators, p.population_size, p.controller_genes)

    def _request(self, phase):
        st, p = self.state, self.params
        n, size = p.n_predators, p.population_size
        pops = np.arange(n)
        if phase == 0:
            # team t = i * P + r evaluates genotype r of population i as predator i
            idx = st.rng.integers(size, size=(n * size, n))
            t = np.arange(n * size)
            idx[t, t // size] = t % size
            self._idx = idx
            self._participants.append(idx)
            return "genotypes", st.genomes[pops[None, :], idx]
        if phase == 1 and p.elite_evaluation and p.elite_evaluations > 0:
            e, t = p.n_elite, np.arange(p.elite_evaluations)
            elite = np.stack([rank(st.fitness[i])[:e] for i in range(n)])  # (n, E)
            # team t re-evaluates the (t // n)-th ranked elite of population (t + generation) % n
            # next to random elites of the others (the rotation shares the teams fairly)
            self._focus = (t + st.generation) % n
            choice = st.rng.integers(e, size=(len(t), n))
            choice[t, self._focus] = t // n
            self._idx = elite[pops[None, :], choice]
            return "elites", st.genomes[pops[None, :], self._idx]
        return None

    def _receive(self, phase, result):
        t = np.arange(len(self._idx))
        # genotype (i, r) in every team it plays i in
        if phase == 0 and self.params.credit == "participations":
            idx = np.concatenate(self._participants)  # (trials x T, n)
            pops = np.arange(self.params.n_predators)
            self._assign_participations(pops[None, :] * self.params.population_size + idx, pops[None, :])
        elif phase == 0:
            pop = t // self.params.population_size
            self._assign((pop, self._idx[t, pop]), result, t, pop)
        elif self.params.elite_evaluation_overwrites:
            self._assign((self._focus, self._idx[t, self._focus]), result, t, self._focus)

    def _summarize(self):
        st = self.state
        best = [int(rank(st.fitness[i])[0]) for i in range(self.params.n_predators)]
        fit = np.array([st.fitness[i, b] for i, b in enumerate(best)])
        specs = [self._genotype_spec((i, b)) for i, b in enumerate(best)]
        return {
            "team": np.stack([st.genomes[i, b] for i, b in enumerate(best)]),
            "best_fitness": float(fit.mean()),
            "pop_fitness": fit,
            "pop_S": np.array([s for s, _ in specs]),
            "pop_label": [lab for _, lab in specs],
        }

    def _breed(self, summary):
        st, p = self.state, self.params
        st.genomes = np.stack(
            [
                self._next_group(g, f, breed_within(st.rng, g, f, p.n_elite, self.n_children))
                for g, f in zip(st.genomes, st.fitness, strict=True)
            ]
        )
        return {}
