"""`Problem`: the benchmark as a problem for an algorithm of your own (issue 39; docs/extending.md): a team's
genes, the built-in methods' evaluator, training starts and budget, and summary.json's held-out score.

A Problem is built from the same composed config as `cone-mj` (experiment/cli.validate), so every override is
checked and refused in the one line the command line gives. Each `evaluate(teams)` call is one generation:
its teams are scored on that generation's training starts (core/seeds.evaluation_seeds, phase 0, as a
built-in method's first batch), counted against `budget`, and the next call is the next generation. With
`run_dir=` and `algorithm=` it writes a run directory in the standard layout as it goes and resumes one
(experiment/problem_run.py), which `cone-mj-report` reads beside the built-ins' runs.
"""

from __future__ import annotations

import time

import numpy as np

from cone_mj.core.layout import gene_names
from cone_mj.core.seeds import evaluation_seeds, validation_seeds
from cone_mj.experiment.keywords import override


class Problem:
    """Teams of predator genotypes scored as the built-in methods score theirs.

    Its config is the one `cone-mj task=... protocol=... seed=... key=value ...` composes. The evaluation pool
    (eval=, workers=) starts at the first evaluation: `close()` it, or use `with`.

    Args:
        task: the task, as `cone-mj task=` (pursuit, validation).
        protocol: the protocol, as `cone-mj protocol=` (quick, lab, paper, ...).
        seed (int): the run's seed: its training starts, validation and held-out lifetimes.
        run_dir (str | Path | None): the run directory to write (or continue), `finish()`ed with the best
            team's held-out test; None: nothing is written.
        algorithm: the name the run is reported under (lower case, e.g. 'my-es'); only with run_dir.
        params: the algorithm's own settings, recorded in the run directory; only with run_dir.
        **overrides (Any): further overrides as keywords: `team_type=2`, `workers=0`, `task__options=...`
            (`__` for a dot) or `**{"protocol.iterations": 100}`.

    Raises:
        ValueError: a bad override (the command line's one line, a UsageError); algorithm= or params=
            without run_dir=; run_dir= without algorithm=.
    """

    def __init__(
        self,
        task: str = "pursuit",
        protocol: str = "lab",
        seed=0,
        *,
        run_dir=None,
        algorithm: str | None = None,
        params: dict | None = None,
        **overrides,
    ):
        from cone_mj.experiment.cli import validate
        from cone_mj.experiment.problem_run import open_run

        self.overrides = [f"task={task}", f"protocol={protocol}", f"seed={seed}"]
        self.overrides += [override(k, v) for k, v in overrides.items()]
        _, self.plan = validate(self.overrides)  # UsageError (a ValueError): the command line's one line
        p = self.plan.params
        self.seed = self.plan.seed
        self.n_predators, self.genes = int(p.n_predators), int(p.controller_genes)
        self.gene_names = gene_names()
        self.init_range = (float(p.init_low), float(p.init_high))  # the protocol's initial genes, uniform
        self.gene_range = (float(p.gene_low), float(p.gene_high))  # where the built-in methods keep genes
        self.reference_method = self.plan.method  # the config's method: cone unless method= says otherwise
        self.generations = int(self.plan.generations)
        self.evaluations_per_generation = int(p.evaluations_per_generation)
        # the team evaluations a complete run of the reference method spends (summary.json's `evaluations`):
        # protocol.generations x its evaluations per generation, which every built-in matches within 2 %
        self.budget = self.generations * self.evaluations_per_generation
        self.evaluations = 0  # team evaluations spent (validation and the held-out score are not counted)
        self.validation_evaluations = 0
        self.generation = 0  # the generation whose training starts the next evaluate() uses
        self.last_result = None  # the EvalResult of the last evaluate(): per-predator fitness, behaviour
        self._pool = None
        self.run = open_run(run_dir, self.plan, algorithm, params, self.budget)
        if self.run is not None:  # a resumed run: its counters
            c = self.run.counters
            self.evaluations, self.validation_evaluations = c["evaluations"], c["validation_evaluations"]
            self.generation = c["generation"]

    @property
    def team_shape(self) -> tuple[int, int]:
        """One team: (n_predators, genes), a predator's genes named by `gene_names`."""
        return (self.n_predators, self.genes)

    @property
    def budget_left(self) -> int:
        """The team evaluations left of the budget."""
        return self.budget - self.evaluations

    def training_seeds(self, n: int, generation: int | None = None) -> np.ndarray:
        """The evaluation seeds (start positions, noise) of `n` teams in a generation.

        They are a built-in method's first batch of that generation, one shared seed under shared_starts.

        Args:
            n: the number of teams.
            generation: the generation; None: the current one (the next evaluate()'s).

        Returns:
            The (n,) seeds.
        """
        g = self.generation if generation is None else int(generation)
        if self.plan.params.shared_starts:
            return np.repeat(evaluation_seeds(self.seed, g, 0, 1), n)
        return evaluation_seeds(self.seed, g, 0, n)

    def evaluate(self, teams) -> np.ndarray:
        """Score teams on this generation's training starts, against the budget; then the next generation.

        Args:
            teams (ArrayLike): (n, n_predators, genes) floats, each gene finite.

        Returns:
            The team fitness (n,).

        Raises:
            ValueError: teams of another dtype or shape or with a non-finite gene, or more teams than the
                budget has left (nothing is evaluated).
        """
        teams = self.checked(teams)
        n = len(teams)
        if n > self.budget_left:
            raise ValueError(
                f"evaluating {n} more teams is not allowed: {self.evaluations} of the budget of "
                f"{self.budget} team evaluations are spent ({self.budget_left} left)"
            )
        if self.run is not None:
            self.run.start()  # config.yaml, versions.json at the first evaluate (or one line, nothing done)
        started = time.perf_counter()
        result = self._evaluate(teams, self.training_seeds(n), f"generation {self.generation} (problem)")
        seconds = time.perf_counter() - started
        self.evaluations += n
        if self.run is not None:  # the batch's best team validated, as a built-in's candidate
            best = teams[int(np.argmax(result.team_fitness))]
            validation = self._validation(best) if self.plan.params.validation_lifetimes else None
            counters = {
                "evaluations": self.evaluations,
                "validation_evaluations": self.validation_evaluations,
                "generation": self.generation,
            }
            self.run.record(teams, result, validation, counters, seconds)
        self.generation += 1
        self.last_result = result
        return np.array(result.team_fitness, dtype=float)

    def validate(self, team) -> float:
        """Score a team as the built-ins choose their best team, on the run's validation lifetimes.

        The validation lifetimes (core/seeds.validation_seeds) are not counted against the budget.

        Args:
            team (ArrayLike): (n_predators, genes) floats.

        Returns:
            Its mean team fitness over the validation lifetimes.

        Raises:
            ValueError: a bad team, or validation off (method.params.validation_lifetimes=0).
        """
        return float(np.mean(self._validation(self._team(team)).team_fitness))

    def _validation(self, team: np.ndarray):
        seeds = validation_seeds(self.seed, self.plan.params.validation_lifetimes)
        if not len(seeds):
            raise ValueError("validation is off (method.params.validation_lifetimes=0): nothing to score on")
        result = self._evaluate(np.repeat(team[None], len(seeds), axis=0), seeds, "validation (problem)")
        self.validation_evaluations += len(seeds)
        return result

    def score(self, team) -> dict:
        """Score a team on the run's held-out lifetimes, as summary.json's `test`.

        Args:
            team (ArrayLike): (n_predators, genes) floats.

        Returns:
            Fitness, capture fitness and the lifetimes with a capture, on the TEST_LIFETIMES held-out
            lifetimes (core/seeds.heldout_seeds).

        Raises:
            ValueError: a bad team.
        """
        from cone_mj.experiment.summary import team_test

        return team_test(self.plan, self._team(team))  # the runner's own held-out test of a run's best team

    @property
    def best_team(self) -> np.ndarray | None:
        """The run's best team so far (run_dir= only): the candidate with the best validation score."""
        return None if self.run is None else self.run.best_team

    def save_state(self, state: dict) -> None:
        """Save the algorithm's state with the Problem's counters and best team: where a killed run resumes.

        A Problem on the same run_dir gives it back with `load_state()`.

        Args:
            state: numpy arrays of numbers and JSON values (no pickle).

        Raises:
            ValueError: a Problem without run_dir=.
        """
        self._needs_run("save_state").save_state(state)

    def load_state(self) -> dict | None:
        """Read the algorithm's state of the checkpoint the run resumed from.

        Returns:
            The state `save_state()` saved, or None in a new run.

        Raises:
            ValueError: a Problem without run_dir=.
        """
        return self._needs_run("load_state").state

    def finish(self) -> dict:
        """Write best_team.npz and summary.json (the best team's held-out `test`); release the run directory.

        Returns:
            The summary.

        Raises:
            ValueError: a Problem without run_dir=, or no evaluate() yet.
        """
        run = self._needs_run("finish")
        if run.best_team is None:
            raise ValueError("finish() is not allowed before an evaluate(): there is no best team to test")
        return run.finish(self.score(run.best_team))

    def _needs_run(self, call: str):
        if self.run is None:
            raise ValueError(f"{call}() is not allowed without run_dir=: there is no run directory")
        return self.run

    def checked(self, teams) -> np.ndarray:
        """Check teams and give them as float64 (n, n_predators, genes).

        Args:
            teams (ArrayLike): (n, n_predators, genes) floats.

        Returns:
            The teams as a contiguous float64 array.

        Raises:
            ValueError: another dtype or shape, or a gene that is not finite (one line naming the value).
        """
        return self._checked(np.asarray(teams), "teams", f"(n, {self.n_predators}, {self.genes}), n >= 1")

    def _team(self, team) -> np.ndarray:
        """One team as float64 (n_predators, genes), each gene finite (one line otherwise)."""
        return self._checked(np.asarray(team)[None], "team", f"({self.n_predators}, {self.genes})")[0]

    def _checked(self, arr: np.ndarray, name: str, want: str) -> np.ndarray:
        """`arr` (n, n_predators, genes) of floats, each finite; `team` stands for arr[0] in the messages."""
        one = name == "team"
        verb = "is" if one else "are"
        if arr.dtype.kind != "f":
            raise ValueError(
                f"{name} of dtype {arr.dtype} {verb} not allowed: give floats (float64 or float32)"
            )
        if arr.ndim != 3 or arr.shape[1:] != self.team_shape or not len(arr):
            shape = arr.shape[1:] if one else arr.shape
            raise ValueError(f"{name} of shape {shape} {verb} not allowed: give {want}")
        bad = np.argwhere(~np.isfinite(arr))
        if len(bad):
            where = ", ".join(str(int(i)) for i in (bad[0][1:] if one else bad[0]))
            value = arr[tuple(bad[0])]
            raise ValueError(f"{name}[{where}]={value} is not allowed: every gene must be finite")
        return np.ascontiguousarray(arr, dtype=np.float64)

    def _evaluate(self, teams: np.ndarray, seeds: np.ndarray, context: str):
        if self._pool is None:
            from cone_mj.experiment.run import make_pool

            self._pool = make_pool(self.plan)
        if getattr(self._pool, "accepts_context", False):  # as the trainer asks the pool (evo/trainer.py)
            return self._pool.evaluate(teams, seeds, context=context)
        return self._pool.evaluate(teams, seeds)

    def close(self) -> None:
        """Stop the evaluation pool (a later evaluation starts it again) and release the run directory.

        A new Problem on the run directory continues the run.
        """
        if self.run is not None:
            self.run.close()
        if self._pool is not None:
            self._pool.close()
            self._pool = None

    def __enter__(self) -> Problem:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
