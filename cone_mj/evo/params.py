"""`EvoParams`: the static settings every method shares (SPEC §5 / Table 3), each checked once, here."""

from __future__ import annotations

import dataclasses
import json
import math
from typing import ClassVar

from cone_mj.core import checks
from cone_mj.core.layout import N_HIDDEN, NEURON_GENES
from cone_mj.evo.operators import BEYOND, n_elite
from cone_mj.evo.specialization import check_bst

TOTAL_GENOTYPES = 600  # Table 3: "Total number of genotypes 600"
# states saved before these fields had these values (each applies to the methods whose Params have it)
_FIELD_DEFAULTS = {
    "hidden_units": N_HIDDEN,
    "neuron_genes": NEURON_GENES,
    "credit": "focal",
    "gdm": "pairwise",
}


@dataclasses.dataclass(frozen=True)
class BudgetShare:
    """`population_size=BudgetShare(scale)`: the method's share of the equal budget at `scale` x the paper's
    populations (protocol.population_scale), computed once, as the Params are built; None: BudgetShare(1)."""

    scale: float = 1.0


@dataclasses.dataclass(frozen=True)
class EvoParams:
    """Static settings shared by all methods; every default is SPEC §5 / Table 3.

    Args:
        n_predators: the team's size, one population per predator (CNE: one population).
        population_size: genotypes per population; None (or a BudgetShare): the method's share of the equal
            budget.
        elite_fraction: the elite portion of each (sub-)population (Table 3; Sect. 3.3.4 says 20 %).
        mutation_p: the burst mutation probability per gene.
        mutation_scale: the Cauchy scale of a mutation.
        mutation_bound: Table 3's mutation range [-bound, bound].
        mutation_beyond: Cauchy draws beyond the bound: "redraw" or "clip".
        gene_low: the lowest gene value (Table 3's weight range).
        gene_high: the highest gene value.
        init_low: the initial genes' lowest value (U[0, 1], Sects. 3.3.4.1, 3.3.7.1).
        init_high: the initial genes' highest value.
        bst: the behavioural specialization threshold (Table 3).
        keep_elite: keep the elite; the paper's children replace the (sub-)population completely.
        shared_starts: beyond the paper: every evaluation of a generation uses the same seed (start
            positions), so selection compares teams on the same epochs instead of on their luck.
        hidden_units: hidden neurons per controller (predator 6; prey 5, Sect. 3.5.1).
        neuron_genes: genes per hidden neuron (predator 24 = 22 in + 2 out; prey 10 = 8 + 2).
        trials: evaluations per genotype, each with fresh random partners, fitness averaged (the paper: 1;
            ESP uses ~10); counted in the budget: the default population sizes shrink by this factor.
        validation_lifetimes: beyond the paper: every generation the method's fittest team is scored on this
            many fixed validation lifetimes and the run's best team is the candidate with the best score, the
            same way for every method; 0: the best generation's own score.

    Raises:
        ValueError: a value outside its range, an inverted gene or init range, or a population too small
            for its elite (one line naming it).
    """

    n_predators: int
    population_size: int | None = None
    elite_fraction: float = 0.25
    mutation_p: float = 0.05
    mutation_scale: float = 0.3
    mutation_bound: float = 1.0
    mutation_beyond: str = "redraw"
    gene_low: float = -10.0
    gene_high: float = 10.0
    init_low: float = 0.0
    init_high: float = 1.0
    bst: float = 0.5
    keep_elite: bool = False
    shared_starts: bool = False
    hidden_units: int = N_HIDDEN
    neuron_genes: int = NEURON_GENES
    trials: int = 1
    validation_lifetimes: int = 5

    method: ClassVar[str] = ""  # the registry name of the Method whose Params this is (set by Method)
    neuron_subpopulations: ClassVar[bool] = False  # MESP/CONE: one sub-population per hidden neuron
    refused: ClassVar[dict[str, str]] = {}  # parameters other methods have that this one refuses: key -> why

    def __post_init__(self):
        object.__setattr__(self, "n_predators", checks.integer("n_predators", self.n_predators, 1))
        for name in ("hidden_units", "neuron_genes"):  # numpy integers -> int (JSON state)
            object.__setattr__(self, name, checks.integer(name, getattr(self, name), 1))
        if self.genotype_genes < 2:  # one-point crossover cuts a genotype in two
            unit = "neuron" if self.neuron_subpopulations else "controller (hidden_units x neuron_genes)"
            raise ValueError(
                f"hidden_units={self.hidden_units}, neuron_genes={self.neuron_genes} is not allowed for "
                f"{self.method or type(self).__name__}: a {unit} genotype needs >= 2 genes for one-point "
                "crossover"
            )
        checks.real("elite_fraction", self.elite_fraction, 0.0, 1.0, open_low=True)
        checks.integer("trials", self.trials, 1, 1000)
        checks.integer("validation_lifetimes", self.validation_lifetimes, 0, 1000)
        if self.population_size is None or isinstance(self.population_size, BudgetShare):
            scale = 1.0 if self.population_size is None else self.population_size.scale
            object.__setattr__(self, "population_size", self.population_for(scale))
        checks.integer("population_size", self.population_size, 1)
        checks.real("mutation_p", self.mutation_p, 0.0, 1.0)
        checks.real("mutation_scale", self.mutation_scale, 0.0, math.inf, open_low=True)
        checks.real("mutation_bound", self.mutation_bound, 0.0, math.inf, open_low=True)
        checks.choice("mutation_beyond", self.mutation_beyond, BEYOND)
        for name in ("gene_low", "gene_high", "init_low", "init_high"):
            checks.real(name, getattr(self, name))
        if not self.gene_low < self.gene_high:
            raise ValueError(
                f"gene range inverted: gene_low={self.gene_low!r} must be < gene_high={self.gene_high!r}"
            )
        if not self.gene_low <= self.init_low <= self.init_high <= self.gene_high:
            raise ValueError(
                f"init range [{self.init_low!r}, {self.init_high!r}] is not allowed: it must be ordered and "
                "lie "
                f"inside the gene range [{self.gene_low!r}, {self.gene_high!r}]"
            )
        check_bst(self.bst)
        for name in ("keep_elite", "shared_starts"):
            checks.boolean(name, getattr(self, name))
        self._check_elite()

    # -- population sizes: one evaluation budget per generation for every method (Sect. 3.8) ---------------
    def reference_population(self, scale: float = 1.0) -> int:
        """CONE's genotypes per population (Table 3: 600 // n): the unit every method's budget is made of.

        Args:
            scale: protocol.population_scale, x the paper's populations.

        Returns:
            The genotypes, x scale, in whole sub-populations of hidden_units and never fewer than the elite
            needs.

        Raises:
            ValueError: an elite_fraction that keeps no genotype of a sub-population (a CheckError).
        """
        u, f = self.hidden_units, self.elite_fraction
        groups = max(TOTAL_GENOTYPES // self.n_predators, u) // u
        if f * groups < 1:  # not even the paper's sub-population keeps an elite
            raise checks.CheckError(
                "elite_fraction",
                f,
                f"it keeps no genotype of a sub-population of {groups}; it must be >= 1/{groups}",
            )
        groups = int(round(groups * scale))
        return u * max(groups, math.ceil(1.0 / f - 1e-9))

    def budget(self, scale: float = 1.0) -> int:
        """The evaluations per generation of every method: CONE's, its genotypes plus its elite teams.

        Args:
            scale: protocol.population_scale, x the paper's populations.

        Returns:
            The team evaluations per generation.
        """
        size = self.reference_population(scale)
        return self.n_predators * size + n_elite(size // self.hidden_units, self.elite_fraction)

    def population_for(self, scale: float = 1.0) -> int:
        """The genotypes per population that spend this method's budget; `trials` divide it.

        CCGA's is the reference size, whose elite re-evaluations make up the difference.

        Args:
            scale: protocol.population_scale, x the paper's populations.

        Returns:
            The population size.
        """
        return self._per_trials(self.reference_population(scale))

    def _per_trials(self, size: int) -> int:
        """`size` genotypes shared by `trials` evaluations each, in whole sub-populations, at least the
        elite."""
        unit = self.subpopulations
        groups = int(round(size / (self.trials * unit)))
        return unit * max(groups, math.ceil(1.0 / self.elite_fraction - 1e-9))

    @property
    def evaluations_per_generation(self) -> int:
        """Team evaluations one generation asks for: trials x genotypes (methods add their elite teams)."""
        return self.trials * self.n_predators * self.subpopulations * self.group_size

    def _check_elite(self) -> None:
        group = self.group_size
        if n_elite(group, self.elite_fraction) < 1:
            need = self.subpopulations * math.ceil(1.0 / self.elite_fraction - 1e-9)
            where = (
                ""
                if self.subpopulations == 1
                else f" (sub-populations of {group} = {self.population_size} // {self.subpopulations})"
            )
            raise ValueError(
                f"population_size={self.population_size} is smaller than the elite{where}: elite_fraction="
                f"{self.elite_fraction} keeps no genotype; need population_size >= {need}"
            )

    @property
    def controller_genes(self) -> int:
        """Genes of one complete controller: hidden_units x neuron_genes (predator 144, prey 50)."""
        return self.hidden_units * self.neuron_genes

    @property
    def subpopulations(self) -> int:
        """Sub-populations per population: hidden_units for MESP/CONE, 1 for CNE/CCGA."""
        return self.hidden_units if self.neuron_subpopulations else 1

    @property
    def genotype_genes(self) -> int:
        """Genes of one genotype: a neuron (MESP/CONE) or a complete controller (CNE/CCGA)."""
        return self.neuron_genes if self.neuron_subpopulations else self.controller_genes

    @property
    def group_size(self) -> int:
        """Genotypes in one (sub-)population, the unit that selection works on."""
        return self.population_size // self.subpopulations

    @property
    def n_elite(self) -> int:
        """Genotypes in the elite portion of one (sub-)population."""
        return n_elite(self.group_size, self.elite_fraction)

    @property
    def gene_span(self) -> float:
        """The width of the gene range, gene_high - gene_low."""
        return float(self.gene_high - self.gene_low)


def check_saved_params(params: EvoParams, saved: dict) -> None:
    """ValueError naming the fields in which a saved state's parameters differ from `params` (fields added
    since it was saved count as their old value)."""
    mine = json.loads(json.dumps(dataclasses.asdict(params)))
    theirs = {**{k: v for k, v in _FIELD_DEFAULTS.items() if k in mine}, **json.loads(json.dumps(saved))}
    if mine != theirs:
        diff = sorted(k for k in mine if mine.get(k) != theirs.get(k))
        raise ValueError(f"state was saved with different parameters: {', '.join(diff)}")
