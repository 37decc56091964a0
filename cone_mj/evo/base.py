"""Shared skeleton of the neuro-evolution methods of Nitschke, Schut & Eiben (2012).

`EvoParams` holds the static settings every method shares (SPEC §5 defaults,
validated); `Method` runs one generation as ask/tell phases (one batch of teams
per phase, so the world evaluator always sees large batches), then `advance()`
breeds the next generation. All randomness comes from one run seed through
SeedSequence: the method's Generator and a uint64 seed per evaluation, so
results do not depend on batching or on how many workers evaluate.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from typing import Any, ClassVar

import numpy as np

from cone_mj.evo.genome import N_HIDDEN, NEURON_GENES, default_population_size
from cone_mj.evo.operators import BEYOND, burst_mutate, n_elite, rank
from cone_mj.evo.specialization import check_bst, specialization

_METHOD_KEY, _EVAL_KEY = 0, 1  # spawn keys of the method Generator and of the evaluation seeds
_LAYOUT_DEFAULTS = {"hidden_units": N_HIDDEN, "neuron_genes": NEURON_GENES}


def method_rng(seed: int) -> np.random.Generator:
    """The Generator a method draws everything from, derived from the run seed."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(_METHOD_KEY,))))


def evaluation_seeds(seed: int, generation: int, phase: int, n: int) -> np.ndarray:
    """uint64 seeds of the `n` evaluations of one phase of one generation (SeedSequence-derived)."""
    ss = np.random.SeedSequence(seed, spawn_key=(_EVAL_KEY, int(generation), int(phase)))
    return ss.generate_state(n, dtype=np.uint64) if n else np.zeros(0, dtype=np.uint64)


def rng_to_json(rng: np.random.Generator) -> str:
    """A Generator's exact state as JSON text (no pickle)."""
    return json.dumps(rng.bit_generator.state)


def rng_from_json(text: str) -> np.random.Generator:
    """The Generator whose state `rng_to_json` wrote."""
    state = json.loads(text)
    bit_generator = getattr(np.random, state["bit_generator"])()
    bit_generator.state = state
    return np.random.Generator(bit_generator)


def check_int(name: str, value, minimum: int) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name}={value!r} is not allowed: it must be an integer >= {minimum}")


def check_real(name: str, value, low: float, high: float, open_low: bool = False) -> None:
    ok = not isinstance(value, bool) and isinstance(value, (int, float, np.number)) and math.isfinite(value)
    ok = ok and (low < value if open_low else low <= value) and value <= high
    if not ok:
        raise ValueError(
            f"{name}={value!r} is not allowed: it must lie in {'(' if open_low else '['}{low}, {high}]"
        )


@dataclasses.dataclass(frozen=True)
class EvoParams:
    """Static settings shared by all methods; every default is SPEC §5 / Table 3."""

    n_predators: int
    population_size: int | None = None  # genotypes per population; None -> default_population_size
    elite_fraction: float = 0.25  # Table 3 (Sect. 3.3.4 says 20 %)
    mutation_p: float = 0.05  # burst mutation probability per gene
    mutation_scale: float = 0.3  # Cauchy scale
    mutation_bound: float = 1.0  # Table 3 mutation range [-1, 1]
    mutation_beyond: str = "redraw"  # Cauchy draws beyond the bound: redraw | clip
    gene_low: float = -10.0  # Table 3 weight range
    gene_high: float = 10.0
    init_low: float = 0.0  # initialisation U[0, 1] (Sects. 3.3.4.1, 3.3.7.1)
    init_high: float = 1.0
    bst: float = 0.5  # behavioural specialization threshold (Table 3)
    keep_elite: bool = False  # paper: children replace the (sub-)population completely
    # beyond the paper: every evaluation of a generation uses the same seed (start positions), so selection
    # compares teams on the same epochs instead of on their luck; False: each evaluation has its own seed
    shared_starts: bool = False
    hidden_units: int = N_HIDDEN  # hidden neurons per controller (predator 6; prey 5, Sect. 3.5.1)
    neuron_genes: int = NEURON_GENES  # genes per hidden neuron (predator 24 = 22 in + 2 out; prey 10 = 8 + 2)

    method: ClassVar[str] = ""
    neuron_subpopulations: ClassVar[bool] = False  # MESP/CONE: one sub-population per hidden neuron

    def __post_init__(self):
        check_int("n_predators", self.n_predators, 1)
        for name in ("hidden_units", "neuron_genes"):
            check_int(name, getattr(self, name), 1)
            object.__setattr__(self, name, int(getattr(self, name)))  # numpy integers -> int (JSON state)
        if self.genotype_genes < 2:  # one-point crossover cuts a genotype in two
            unit = "neuron" if self.neuron_subpopulations else "controller (hidden_units x neuron_genes)"
            raise ValueError(
                f"hidden_units={self.hidden_units}, neuron_genes={self.neuron_genes} is not allowed for "
                f"{self.method or type(self).__name__}: a {unit} genotype needs >= 2 genes for one-point crossover"
            )
        if self.population_size is None:
            object.__setattr__(
                self,
                "population_size",
                default_population_size(self.method, self.n_predators, self.hidden_units),
            )
        check_int("population_size", self.population_size, 1)
        check_real("elite_fraction", self.elite_fraction, 0.0, 1.0, open_low=True)
        check_real("mutation_p", self.mutation_p, 0.0, 1.0)
        check_real("mutation_scale", self.mutation_scale, 0.0, math.inf, open_low=True)
        check_real("mutation_bound", self.mutation_bound, 0.0, math.inf, open_low=True)
        if self.mutation_beyond not in BEYOND:
            raise ValueError(
                f"mutation_beyond={self.mutation_beyond!r} is not allowed; allowed: {', '.join(BEYOND)}"
            )
        for name in ("gene_low", "gene_high", "init_low", "init_high"):
            check_real(name, getattr(self, name), -math.inf, math.inf)
        if not self.gene_low < self.gene_high:
            raise ValueError(
                f"gene range inverted: gene_low={self.gene_low!r} must be < gene_high={self.gene_high!r}"
            )
        if not self.gene_low <= self.init_low <= self.init_high <= self.gene_high:
            raise ValueError(
                f"init range [{self.init_low!r}, {self.init_high!r}] is not allowed: it must be ordered and lie "
                f"inside the gene range [{self.gene_low!r}, {self.gene_high!r}]"
            )
        check_bst(self.bst)
        for name in ("keep_elite", "shared_starts"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name}={getattr(self, name)!r} is not allowed: it must be True or False")
        self._check_elite()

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
        return float(self.gene_high - self.gene_low)


@dataclasses.dataclass(frozen=True)
class EvalRequest:
    """One batch of teams to evaluate: (n_teams, n_predators, controller_genes) with a uint64 seed each."""

    phase: str
    generation: int
    teams: np.ndarray
    seeds: np.ndarray


@dataclasses.dataclass
class State:
    """Evolving state common to all methods (exactly resumable through `Method.state_dict`)."""

    generation: int
    rng: np.random.Generator
    genomes: np.ndarray  # CNE (P, G), CCGA (n, P, G), MESP/CONE (n, u, m, L); G = u L (default 6 x 24)
    fitness: np.ndarray  # genomes.shape[:-1]
    switches: np.ndarray  # A of the evaluation that gave each genotype its fitness
    possible: np.ndarray  # N of that evaluation
    label: np.ndarray  # label index of that evaluation
    labels: tuple
    total_evaluations: int
    best_team: np.ndarray  # (n, G) the team of the last evaluated generation
    best_fitness: float | None
    run_best_team: np.ndarray  # (n, G) best team over the run so far
    run_best_fitness: float | None
    run_best_generation: int
    fitness_history: np.ndarray  # (generations, n_pop) fitness of each population's fittest controller
    s_history: np.ndarray  # (generations, n_pop) S of each population's fittest controller


class Method:
    """A neuro-evolution method: ask() batches, tell() results, advance() breeds."""

    name: ClassVar[str] = ""
    Params: ClassVar[type] = EvoParams

    def __init__(self, params: EvoParams | None = None, *, seed: int = 0, **overrides):
        if params is None:
            params = self.Params(**overrides)
        elif overrides:
            params = dataclasses.replace(params, **overrides)
        if not isinstance(params, self.Params):
            raise ValueError(f"{self.name} needs {self.Params.__name__}, got {type(params).__name__}")
        check_int("seed", seed, 0)
        self.params, self.seed = params, int(seed)
        self.state = self._initial_state(method_rng(self.seed))
        self._reset_generation()

    # -- what each method provides -------------------------------------------------
    @property
    def n_populations(self) -> int:
        return self.params.n_predators

    def _genome_shape(self) -> tuple[int, ...]:
        raise NotImplementedError

    def _request(self, phase: int) -> tuple[str, np.ndarray] | None:
        """The (phase name, teams) of evaluation phase `phase`, or None when the generation is evaluated."""
        raise NotImplementedError

    def _receive(self, phase: int, result) -> None:
        raise NotImplementedError

    def _summarize(self) -> dict:
        """After evaluation: fittest controller per population and the team (see docs/algorithms.md)."""
        raise NotImplementedError

    def _breed(self, summary: dict) -> dict:
        """Selection, recombination and mutation (and CONE's adaptation); extra record fields."""
        raise NotImplementedError

    # -- ask / tell ----------------------------------------------------------------
    def ask(self) -> EvalRequest | None:
        """The next batch of this generation, or None once every phase is evaluated."""
        if self._pending is not None:
            raise RuntimeError("tell() the result of the previous ask() before asking again")
        if self._evaluated:
            return None
        built = self._request(self._phase)
        if built is None:
            self._evaluated = True
            return None
        phase_name, teams = built
        if self.params.shared_starts:  # one seed for the whole generation, every phase
            seeds = np.repeat(evaluation_seeds(self.seed, self.state.generation, 0, 1), len(teams))
        else:
            seeds = evaluation_seeds(self.seed, self.state.generation, self._phase, len(teams))
        self._pending = EvalRequest(phase_name, self.state.generation, np.ascontiguousarray(teams), seeds)
        self._asked_at = time.perf_counter()
        return self._pending

    def tell(self, result) -> None:
        """Take the EvalResult of the batch from the last ask()."""
        req = self._pending
        if req is None:
            raise RuntimeError("tell() without a pending ask()")
        expected = (len(req.teams), self.params.n_predators)
        if np.shape(result.fitness) != expected:
            raise ValueError(f"result fitness has shape {np.shape(result.fitness)}, expected {expected}")
        self._eval_seconds += time.perf_counter() - self._asked_at
        self._evaluations += len(req.teams)
        self._iterations += int(result.iterations)
        capture = getattr(result, "capture_fitness", None)  # the task's own fitness, without shaping terms
        capture = result.team_fitness if capture is None else capture
        if self._phase == 0:
            self._mean_fitness = float(np.mean(result.team_fitness)) if len(req.teams) else float("nan")
            self._mean_capture = float(np.mean(capture)) if len(req.teams) else float("nan")
        if len(req.teams):
            top = float(np.max(capture))
            self._max_capture = top if math.isnan(self._max_capture) else max(self._max_capture, top)
        self.state.labels = tuple(result.labels)
        self._receive(self._phase, result)
        self._pending = None
        self._phase += 1

    def step(self, evaluate) -> dict:
        """One generation with `evaluate(teams, seeds) -> EvalResult`; returns its record."""
        while (req := self.ask()) is not None:
            self.tell(evaluate(req.teams, req.seeds))
        return self.advance()

    def advance(self) -> dict:
        """Breed the next generation from the evaluated one; return this generation's record."""
        if not self._evaluated:
            raise RuntimeError("evaluate every batch of this generation (ask() until None) before advance()")
        st, summary = self.state, self._summarize()
        st.best_team, st.best_fitness = summary["team"], float(summary["best_fitness"])
        if st.run_best_fitness is None or st.best_fitness > st.run_best_fitness:
            st.run_best_team, st.run_best_fitness = st.best_team.copy(), st.best_fitness
            st.run_best_generation = st.generation
        st.fitness_history = np.vstack([st.fitness_history, summary["pop_fitness"][None]])
        st.s_history = np.vstack([st.s_history, summary["pop_S"][None]])
        extra = self._breed(summary)
        st.total_evaluations += self._evaluations
        record = {
            "generation": st.generation,
            "best_fitness": st.best_fitness,
            "mean_fitness": self._mean_fitness,
            "max_capture_fitness": self._max_capture,
            "mean_capture_fitness": self._mean_capture,
            "pop_best_fitness": [float(x) for x in summary["pop_fitness"]],
            "pop_S": [float(x) for x in summary["pop_S"]],
            "pop_label": [self._label_name(i) for i in summary["pop_label"]],
            "pop_specialized": [bool(x < self.params.bst) for x in summary["pop_S"]],
            "gst": None,
            "sst": None,
            "n_between_recombinations": 0,
            "evaluations": self._evaluations,
            "total_evaluations": st.total_evaluations,
            "iterations": self._iterations,
            "eval_seconds": self._eval_seconds,
            "evals_per_second": self._evaluations / self._eval_seconds
            if self._eval_seconds > 0
            else float("nan"),
        }
        record.update(extra)
        st.generation += 1
        self._reset_generation()
        return record

    # -- helpers shared by the methods ----------------------------------------------
    def _initial_state(self, rng: np.random.Generator) -> State:
        p = self.params
        shape = self._genome_shape()
        genomes = rng.uniform(p.init_low, p.init_high, size=shape)
        team = np.zeros((p.n_predators, p.controller_genes))
        return self._make_state(
            generation=0, rng=rng, genomes=genomes, fitness=np.full(shape[:-1], np.nan),
            switches=np.zeros(shape[:-1], np.int64), possible=np.zeros(shape[:-1], np.int64),
            label=np.zeros(shape[:-1], np.int64), labels=(), total_evaluations=0,
            best_team=team, best_fitness=None, run_best_team=team.copy(), run_best_fitness=None,
            run_best_generation=-1, fitness_history=np.zeros((0, self.n_populations)),
            s_history=np.zeros((0, self.n_populations)),
        )  # fmt: skip

    def _make_state(self, **fields) -> State:
        return State(**fields)

    def _reset_generation(self) -> None:
        self._phase, self._pending, self._evaluated = 0, None, False
        self._evaluations = self._iterations = 0
        self._eval_seconds, self._mean_fitness = 0.0, float("nan")
        self._mean_capture, self._max_capture = float("nan"), float("nan")

    def _assign(self, index: tuple, result, teams, predators) -> None:
        """Genotypes at `index` take fitness and summaries of result[teams, predators]."""
        st = self.state
        st.fitness[index] = np.asarray(result.fitness)[teams, predators]
        st.switches[index] = np.asarray(result.switches)[teams, predators]
        st.possible[index] = np.asarray(result.possible)[teams, predators]
        st.label[index] = np.argmax(np.asarray(result.label_counts)[teams, predators], axis=-1)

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
            self.state.rng, children, p.mutation_p, p.mutation_scale, p.mutation_bound, p.mutation_beyond,
            p.gene_low, p.gene_high,
        )  # fmt: skip
        if not p.keep_elite:
            return children
        return np.concatenate([genomes[rank(fitness)[: p.n_elite]], children])

    @property
    def n_children(self) -> int:
        """Children bred per (sub-)population: all of it, or all but the kept elite."""
        p = self.params
        return p.group_size - (p.n_elite if p.keep_elite else 0)

    # -- exact resume without pickle --------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """The state as numpy arrays and JSON-able scalars (Generator state as JSON text)."""
        if self._phase != 0 or self._pending is not None:
            raise RuntimeError("state_dict() is only available between generations (after advance())")
        out: dict[str, Any] = {
            "method": self.name,
            "seed": self.seed,
            "params": dataclasses.asdict(self.params),
        }
        for f in dataclasses.fields(self.state):
            value = getattr(self.state, f.name)
            if isinstance(value, np.random.Generator):
                value = rng_to_json(value)
            elif isinstance(value, np.ndarray):
                value = value.copy()
            elif isinstance(value, tuple):
                value = list(value)
            out[f.name] = value
        return out

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore a `state_dict()` of the same method with the same parameters."""
        if d.get("method") != self.name:
            raise ValueError(f"state of method {d.get('method')!r} cannot be loaded into {self.name!r}")
        mine = json.loads(json.dumps(dataclasses.asdict(self.params)))
        # states saved before the layout fields existed had the default layout
        theirs = {**_LAYOUT_DEFAULTS, **json.loads(json.dumps(d["params"]))}
        if mine != theirs:
            diff = sorted(k for k in mine if mine.get(k) != theirs.get(k))
            raise ValueError(f"state was saved with different parameters: {', '.join(diff)}")
        self.seed = int(d["seed"])
        for f in dataclasses.fields(self.state):
            current, value = getattr(self.state, f.name), d[f.name]
            if isinstance(current, np.random.Generator):
                value = rng_from_json(str(value))
            elif isinstance(current, np.ndarray):
                value = np.array(value, dtype=current.dtype)
            elif isinstance(current, tuple):
                value = tuple(str(x) for x in value)
            elif value is not None and isinstance(current, int) and not isinstance(current, bool):
                value = int(value)
            setattr(self.state, f.name, value)
        self._reset_generation()
