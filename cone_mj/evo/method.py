"""`Method`: one generation of a neuro-evolution method as batches asked and told, then `advance()` breeds the
next.

One batch of teams per phase, so the world evaluator always sees large
batches; the whole state round-trips through `state_dict()` without pickle. The runner drives the batches with
their seeds and behaviour counts (`ask_batch`/`tell_batch`); `ask`/`tell` are the public ask/tell protocol
(cone_mj/evo/strategy.py) that every method shares with the strategies written outside cone_mj.
Where the generation in progress stands (phase, pending batch, counts) is evo/generation.py; what a method
does to its populations (initial state, fitness assigned, a group bred) evo/populations.py.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import numpy as np

from cone_mj.core import checks
from cone_mj.core.seeds import evaluation_seeds, method_rng, validation_seeds
from cone_mj.evo.generation import Generation
from cone_mj.evo.params import EvoParams, check_saved_params
from cone_mj.evo.populations import Populations
from cone_mj.evo.public_face import PublicAskTell
from cone_mj.evo.state import EvalRequest, pool_trials, restore_fields, state_fields


class Method(PublicAskTell, Populations):
    """A neuro-evolution method: ask_batch() batches, tell_batch() results, advance() breeds.

    Args:
        params: the method's Params (its `Params` class); None: built from `overrides`.
        seed: the method's seed: every random number it draws (method_rng).
        **overrides (Any): Params keywords, replacing those of `params` (or building it).

    Raises:
        ValueError: a parameter this method refuses, Params of another class, a bad seed or value (one
            line naming it).
    """

    name: ClassVar[str] = ""  # the registry name (cone_mj.evo.registry); "" for an abstract base
    order: ClassVar[int] = 100  # place in listings (the paper's order: CNE, CCGA, MESP, CONE)
    variants: ClassVar[dict[str, dict]] = {}  # further registry names: this method with fixed parameters
    Params: ClassVar[type] = EvoParams

    def __init_subclass__(cls, **kwargs):
        """The name is written once, here: a named method's own Params class takes it (for its messages)."""
        super().__init_subclass__(**kwargs)
        if cls.name and cls.Params is not EvoParams and "method" not in vars(cls.Params):
            cls.Params.method = cls.name

    def __init__(self, params: EvoParams | None = None, *, seed: int = 0, **overrides):
        refused = sorted(set(overrides) & set(self.Params.refused))
        if refused:
            raise checks.CheckError(
                refused[0],
                overrides[refused[0]],
                self.Params.refused[refused[0]],
                f"{refused[0]} is not allowed for {self.name}: {self.Params.refused[refused[0]]}",
            )
        if params is None:
            params = self.Params(**overrides)
        elif overrides:
            params = dataclasses.replace(params, **overrides)
        if not isinstance(params, self.Params):
            raise ValueError(f"{self.name} needs {self.Params.__name__}, got {type(params).__name__}")
        checks.run_seed("seed", seed)
        self.params, self.seed = params, int(seed)
        self.state = self._initial_state(method_rng(self.seed))
        self._reset_generation()

    # -- what each method provides -------------------------------------------------
    @property
    def n_populations(self) -> int:
        """The populations the method evolves: one per predator."""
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

    # -- the batches the runner evaluates ------------------------------------------
    def ask_batch(self) -> EvalRequest | None:
        """Ask for the next batch of this generation, with its evaluation seeds.

        Returns:
            The EvalRequest, or None once every phase is evaluated.

        Raises:
            RuntimeError: a previous batch not yet told.
        """
        gen = self._generation
        if gen.pending is not None:
            raise RuntimeError("tell_batch() the result of the previous ask_batch() before asking again")
        if gen.evaluated:
            return None
        built = self._request(gen.phase)
        if built is None:
            gen.evaluated = True
            return None
        phase_name, teams = built
        if gen.phase == 0 and self.params.trials > 1:  # each genotype again, with fresh random partners
            teams = np.concatenate([teams] + [self._request(0)[1] for _ in range(self.params.trials - 1)])
        if self.params.shared_starts:  # one seed for the whole generation, every phase
            seeds = np.repeat(evaluation_seeds(self.seed, self.state.generation, 0, 1), len(teams))
        else:
            seeds = evaluation_seeds(self.seed, self.state.generation, gen.phase, len(teams))
        return gen.asked(EvalRequest(phase_name, self.state.generation, np.ascontiguousarray(teams), seeds))

    def tell_batch(self, result) -> None:
        """Take the EvalResult of the batch from the last ask_batch().

        Args:
            result (EvalResult): the evaluator's result of that batch (fitness and behaviour counts).
        """
        gen = self._generation
        gen.count(result, self.params.n_predators)
        self.state.labels = tuple(result.labels)
        if gen.phase == 0:
            self._phase0_result = result  # every trial's teams apart (credit=participations reads them)
        if gen.phase == 0 and self.params.trials > 1:
            result = pool_trials(result, self.params.trials)
        self._receive(gen.phase, result)
        gen.told()

    # -- the candidate team, scored the same way for every method ----------------------------
    def validation_request(self) -> EvalRequest | None:
        """Ask for the validation of the team this method holds fittest, after every phase is evaluated.

        Returns:
            The team once per validation lifetime (fixed seeds, apart from the evolution's), or None when
            validation_lifetimes is 0 (the run keeps the generation's own score).

        Raises:
            RuntimeError: a batch of the generation not yet evaluated.
        """
        gen = self._generation
        if not gen.evaluated:
            raise RuntimeError(
                "evaluate every batch of this generation (ask_batch() until None) before validating"
            )
        if not self.params.validation_lifetimes:
            return None
        gen.summary = self._summarize()
        seeds = validation_seeds(self.seed, self.params.validation_lifetimes)
        teams = np.repeat(np.asarray(gen.summary["team"], dtype=float)[None], len(seeds), axis=0)
        return EvalRequest("validation", self.state.generation, teams, seeds)

    def tell_validation(self, result) -> None:
        """Take the candidate's validation result: its mean team fitness is the score of the run's best team.

        Args:
            result (EvalResult): the evaluator's result of validation_request()'s batch.

        Raises:
            RuntimeError: no validation_request() was asked.
        """
        if self._generation.summary is None:
            raise RuntimeError("tell_validation() without a validation_request()")
        self._generation.count_validation(result)

    def step(self, evaluate) -> dict:
        """Run one generation with `evaluate(teams, seeds) -> EvalResult`, its candidate validated.

        Args:
            evaluate (Callable): evaluate(teams, seeds) -> EvalResult.

        Returns:
            The generation's record (metrics.csv's row).
        """
        return self.run_generation(lambda req: evaluate(req.teams, req.seeds))

    def run_generation(self, answer) -> dict:
        """Run the generation loop: each ask_batch() (and the validation) answered, then advance().

        Args:
            answer (Callable): answer(request: EvalRequest) -> EvalResult.

        Returns:
            The generation's record.
        """
        while (req := self.ask_batch()) is not None:
            self.tell_batch(answer(req))
        if (req := self.validation_request()) is not None:
            self.tell_validation(answer(req))
        return self.advance()

    def advance(self) -> dict:
        """Breed the next generation from the evaluated one.

        Returns:
            The evaluated generation's record (metrics.csv's row).

        Raises:
            RuntimeError: a batch of the generation not yet evaluated.
        """
        st, gen = self.state, self._generation
        if not gen.evaluated:
            raise RuntimeError(
                "evaluate every batch of this generation (ask_batch() until None) before advance()"
            )
        summary = gen.summary if gen.summary is not None else self._summarize()
        st.best_team, st.best_fitness = summary["team"], float(summary["best_fitness"])
        score = st.best_fitness if gen.validation is None else gen.validation  # the candidate's score
        if st.run_best_fitness is None or score > st.run_best_fitness:
            st.run_best_team, st.run_best_fitness = st.best_team.copy(), score
            st.run_best_generation = st.generation
        st.fitness_history = np.vstack([st.fitness_history, summary["pop_fitness"][None]])
        st.s_history = np.vstack([st.s_history, summary["pop_S"][None]])
        extra = self._breed(summary)
        st.total_evaluations += gen.evaluations
        record = {
            "generation": st.generation,
            "best_fitness": st.best_fitness,
            **gen.fitness_fields(),
            "pop_best_fitness": [float(x) for x in summary["pop_fitness"]],
            "pop_S": [float(x) for x in summary["pop_S"]],
            "pop_label": [self._label_name(i) for i in summary["pop_label"]],
            "pop_specialized": [bool(x < self.params.bst) for x in summary["pop_S"]],
            "gst": None,
            "sst": None,
            "n_between_recombinations": 0,
            **gen.count_fields(st.total_evaluations),
        }
        record.update(extra)
        st.generation += 1
        self._reset_generation()
        return record

    # -- helpers shared by the methods: cone_mj/evo/populations.py ----------------------
    def _reset_generation(self) -> None:
        self._generation = Generation()
        self._participants = []  # phase 0's team indices, one per trial (credit=participations reads them)
        self._phase0_result = None  # phase 0's result, every trial's teams apart
        self._next = None  # tell(): the next batch of the generation, built once it was told
        self._open = None  # the batch of the last ask(), until it is told

    @property
    def n_children(self) -> int:
        """Children bred per (sub-)population: all of it, or all but the kept elite."""
        p = self.params
        return p.group_size - (p.n_elite if p.keep_elite else 0)

    # -- exact resume without pickle --------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Save the state as numpy arrays and JSON-able scalars (the Generator's state as JSON text).

        Returns:
            The state, for load_state_dict() (no pickle).

        Raises:
            RuntimeError: a call inside a generation (only between generations, after advance()).
        """
        if self._generation.phase != 0 or self._generation.pending is not None:
            raise RuntimeError("state_dict() is only available between generations (after advance())")
        return {
            "method": self.name,
            "seed": self.seed,
            "params": dataclasses.asdict(self.params),
            **state_fields(self.state),
        }

    def load_state_dict(self, d: dict[str, Any]) -> None:
        """Restore a `state_dict()` of the same method with the same parameters.

        Args:
            d: the state_dict().

        Raises:
            ValueError: a state of another method, or saved with other parameters (one line naming them).
        """
        if d.get("method") != self.name:
            raise ValueError(f"state of method {d.get('method')!r} cannot be loaded into {self.name!r}")
        check_saved_params(self.params, d["params"])
        self.seed = int(d["seed"])
        restore_fields(self.state, d)
        self._reset_generation()
