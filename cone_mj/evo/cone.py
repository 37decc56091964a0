"""CONE, collective neuro-evolution (Nitschke, Schut & Eiben 2012, Sects. 2.4 and 3.3.7).

MESP plus: (1) elite controller evaluation: controller k of a population is the
k-th ranked elite genotype of each of its sub-populations, the k-th controllers
of all populations play together and the team fitness overwrites each neuron's
fitness; (2) recombination between populations, regulated by the SDM
(behavioural similarity of the populations' fittest controllers) and the GDM
(genetic similarity of sub-populations); (3) adaptation of GST and SST.
CONE-1..4 (Sect. 4.6) are flags: use_gdm, use_sdm, both, elite_evaluation.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cone_mj.core import checks
from cone_mj.evo.mesp import MESP, MESPParams
from cone_mj.evo.operators import breed_between, rank
from cone_mj.evo.params import EvoParams
from cone_mj.evo.regulation import (
    GDM,
    adapt_gst,
    adapt_sst,
    all_pairs,
    candidate_distances,
    elite_portions,
    fitness_stagnated,
    gdm_match,
    sdm_candidates,
)
from cone_mj.evo.specialization import specialization
from cone_mj.evo.state import State

VARIANTS = {
    "cone-1": {"use_gdm": False},
    "cone-2": {"use_sdm": False},
    "cone-3": {"use_gdm": False, "use_sdm": False},
    "cone-4": {"elite_evaluation": False},
}
"""The Sect. 4.6 ablations CONE-1..4 as CONEParams overrides (SPEC §5, §10): registry name -> fixed flags."""


@dataclasses.dataclass(frozen=True)
class CONEParams(MESPParams):
    """CONE settings: MESP's plus the CONE mechanisms (Table 3; SPEC §5 and §10 for dGST, dSST).

    Args:
        elite_evaluation: elite controller evaluation; False: CONE-4.
        use_gdm: the genetic similarity test; False: CONE-1 (every matched pair of SDM-similar populations
            recombines).
        use_sdm: the behavioural similarity test; False: CONE-2 (every population pair is a candidate);
            both False: CONE-3.
        gst_window: V, the generations the GST adapts over (Table 3).
        sst_window: W, the generations the SST adapts over (Table 3).
        delta_gst: the GST's adaptation step.
        delta_sst: the SST's adaptation step.
        initial_gst: the GST to start from; None: U[0, 1] (Sect. 2.3).
        initial_sst: the SST to start from; None: U[0, 1].
        gdm: the genotype distance: "pairwise" (the mean over elite pairs) or "centroid".

    Raises:
        ValueError: a value outside its range (one line naming it).
    """

    elite_evaluation: bool = True
    use_gdm: bool = True
    use_sdm: bool = True
    gst_window: int = 10
    sst_window: int = 20
    delta_gst: float = 0.05
    delta_sst: float = 0.05
    initial_gst: float | None = None
    initial_sst: float | None = None
    gdm: str = "pairwise"

    def __post_init__(self):
        super().__post_init__()
        for name in ("elite_evaluation", "use_gdm", "use_sdm"):
            checks.boolean(name, getattr(self, name))
        checks.integer("gst_window", self.gst_window, 1)
        checks.integer("sst_window", self.sst_window, 1)
        for name in ("delta_gst", "delta_sst"):
            checks.real(name, getattr(self, name), 0.0, 1.0)
        checks.choice("gdm", self.gdm, tuple(GDM))
        for name in ("initial_gst", "initial_sst"):
            if getattr(self, name) is not None:
                checks.real(name, getattr(self, name), 0.0, 1.0)

    def population_for(self, scale: float = 1.0) -> int:
        """The reference size (Table 3: 600 // n); without elite evaluation (CONE-4) MESP's rule.

        Args:
            scale: protocol.population_scale, x the paper's populations.

        Returns:
            The population size.
        """
        if not self.elite_evaluation:
            return super().population_for(scale)
        return EvoParams.population_for(self, scale)

    @property
    def evaluations_per_generation(self) -> int:
        """The team evaluations one generation spends: MESP's plus the elite controller teams."""
        return super().evaluations_per_generation + (self.n_elite if self.elite_evaluation else 0)

    @property
    def between_recombination(self) -> bool:
        """CONE-3 (neither GDM nor SDM) has no recombination between populations (SPEC §10)."""
        return self.use_gdm or self.use_sdm


@dataclasses.dataclass
class CONEState(State):
    """MESP's state plus the thresholds and the recombination history they adapt on.

    Args:
        gst: the genetic similarity threshold.
        sst: the specialization similarity threshold.
        rec_history: the recombinations between populations, one count per generation.
        gst_window_start: the generation the GST window started at (it restarts after each adaptation).
        sst_window_start: the generation the SST window started at.
    """

    gst: float = 0.0
    sst: float = 0.0
    rec_history: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0, np.int64))
    gst_window_start: int = 0
    sst_window_start: int = 0


class CONE(MESP):
    """Collective neuro-evolution; CONE-1..4 through CONEParams flags (see VARIANTS).

    Built as every Method: `CONE(CONEParams(...), seed=...)` or `CONE(seed=..., **CONEParams keywords)`.
    """

    name = "cone"
    order = 3
    variants = VARIANTS
    Params = CONEParams

    def _make_state(self, **fields) -> CONEState:
        rng, p = fields["rng"], self.params
        gst = rng.uniform() if p.initial_gst is None else p.initial_gst
        sst = rng.uniform() if p.initial_sst is None else p.initial_sst
        return CONEState(**fields, gst=float(gst), sst=float(sst))

    def _reset_generation(self) -> None:
        super()._reset_generation()
        self._elite_result = self._elite_teams = None

    # -- step 3: elite controller evaluation -------------------------------------------
    def _request(self, phase):
        if phase == 0:
            return super()._request(0)
        if phase == 1 and self.params.elite_evaluation:
            st, p = self.state, self.params
            n, u, e = p.n_predators, p.hidden_units, p.n_elite
            elite = np.array([[rank(st.fitness[i, j])[:e] for j in range(u)] for i in range(n)])
            self._idx = elite.transpose(2, 0, 1)  # (E, n, u): team k = k-th ranked elites everywhere
            self._elite_teams = self._controllers(self._idx)
            return "elites", self._elite_teams
        return None

    def _receive(self, phase, result):
        if phase == 0:
            return super()._receive(0, result)
        e, n, u = self._idx.shape
        k, pop, sub = np.broadcast_arrays(
            np.arange(e)[:, None, None], np.arange(n)[None, :, None], np.arange(u)[None, None, :]
        )
        self._assign((pop, sub, self._idx), result, k, pop)  # utility overwrites every participant
        self._elite_result = result

    def _summarize(self):
        """With elite evaluation, the fittest controllers are those of the best elite team."""
        r = self._elite_result
        if r is None:
            return super()._summarize()
        k = int(np.argmax(np.asarray(r.team_fitness)))
        fit = np.asarray(r.fitness, dtype=float)[k]
        return {
            "team": self._elite_teams[k],
            "best_fitness": float(fit.mean()),
            "pop_fitness": fit,
            "pop_S": np.atleast_1d(specialization(np.asarray(r.switches)[k], np.asarray(r.possible)[k])),
            "pop_label": [int(x) for x in np.argmax(np.asarray(r.label_counts)[k], axis=-1)],
        }

    # -- steps 4-7: selection and recombination within/between, mutation, adaptation ---------
    def _breed(self, summary):
        st, p, n = self.state, self.params, self.params.n_predators
        gst, sst = st.gst, st.sst
        pop_pairs, matches, distances, floor = [], [], [], None
        if n >= 2:  # every sub-population pair's distance, once: the floor, and the candidates' edges below
            every = candidate_distances(
                elite_portions(st.genomes, st.fitness, p.n_elite), all_pairs(n), p.gdm
            )
            floor = min(d for d, *_ in every)
        if n >= 2 and p.between_recombination:
            S = summary["pop_S"]
            if p.use_sdm:
                pop_pairs = sdm_candidates(S, summary["pop_label"], S < p.bst, sst)
            else:
                pop_pairs = all_pairs(n)
            wanted = set(pop_pairs)
            # gdm_match sorts them: the order is immaterial
            edges = [e for e in every if (e[1], e[3]) in wanted]
            distances = [d for d, *_ in edges]
            matches = gdm_match(edges, gst if p.use_gdm else None)
        new = np.empty_like(st.genomes)
        paired = set()
        for i, a, j, b, _ in matches:
            g, f = st.genomes, st.fitness
            ca, cb = breed_between(st.rng, g[i, a], f[i, a], g[j, b], f[j, b], p.n_elite, self.n_children)
            new[i, a] = self._next_group(g[i, a], f[i, a], ca)
            new[j, b] = self._next_group(g[j, b], f[j, b], cb)
            paired.update({(i, a), (j, b)})
        for i in range(n):
            for j in range(p.hidden_units):
                if (i, j) not in paired:
                    new[i, j] = self._breed_subpopulation(i, j)
        st.genomes = new
        st.rec_history = np.append(st.rec_history, len(matches)).astype(np.int64)
        self._adapt()
        return {
            "gst": gst,
            "sst": sst,
            "gst_next": st.gst,
            "sst_next": st.sst,
            "n_between_recombinations": len(matches),
            "n_candidate_pairs": len(pop_pairs),
            # GDM distances of the candidate sub-population pairs, next to the GST they are compared with
            "gdm_min": float(np.min(distances)) if distances else None,
            "gdm_median": float(np.median(distances)) if distances else None,
            "gdm_floor": floor,  # over every sub-population pair of every population pair, candidates or not
            "between_pairs": [[int(i), int(a), int(j), int(b)] for i, a, j, b, _ in matches],
        }

    def _adapt(self) -> None:
        """Step 7: GST after V stagnant generations, SST after W (windows restart once adapted)."""
        st, p = self.state, self.params
        t = len(st.fitness_history) - 1
        if t - st.gst_window_start >= p.gst_window:
            fw = st.fitness_history[t - p.gst_window : t + 1]
            if fitness_stagnated(fw):
                st.gst = adapt_gst(st.gst, fw, st.rec_history[t - p.gst_window : t + 1], p.delta_gst)
                st.gst_window_start = t
        if t - st.sst_window_start >= p.sst_window:
            fw = st.fitness_history[t - p.sst_window : t + 1]
            if fitness_stagnated(fw):
                st.sst = adapt_sst(st.sst, fw, st.s_history[t - p.sst_window : t + 1], p.delta_sst)
                st.sst_window_start = t
