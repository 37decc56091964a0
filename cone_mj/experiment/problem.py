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

from cone_mj.core.layout import N_HIDDEN, N_IR, N_LIGHT
from cone_mj.core.seeds import evaluation_seeds, validation_seeds
from cone_mj.tasks.registry import selectors

WHEELS = ("left", "right")  # the predator net's outputs, in order (world/builder.py: the actuators)


def gene_names() -> tuple[str, ...]:
    """What each of a predator's genes is, in the order control/nets.PredatorNet reads them: hidden neuron k
    is genes [24k, 24k + 24), its input weights from the IR sensors, the light sensors and the previous
    hidden activations, then its weights to the two wheel outputs."""
    inputs = (
        [f"ir{i}" for i in range(N_IR)]
        + [f"light{i}" for i in range(N_LIGHT)]
        + [f"hidden{j}" for j in range(N_HIDDEN)]
    )
    return tuple(f"h{k}.{name}" for k in range(N_HIDDEN) for name in inputs + [f"to_{w}" for w in WHEELS])


def override(key: str, value) -> str:
    """One keyword as a command-line override: `a__b` is `a.b`, a task family's selector is `task.<it>`, and
    the value is written as Hydra reads it (None null, booleans true/false, lists [a,b])."""
    key = key.replace("__", ".")
    if key in selectors():
        key = f"task.{key}"
    return f"{key}={_hydra_value(value)}"


def _hydra_value(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_hydra_value(v) for v in value) + "]"
    return str(value)


class Problem:
    """Teams of predator genotypes scored as the built-in methods score theirs.

    `Problem(task="pursuit", protocol="lab", seed=0, **overrides)`: the config `cone-mj task=... protocol=...
    seed=... key=value ...` composes (overrides as keywords: `team_type=2`, `workers=0`, `task__options=...`
    or `**{"protocol.iterations": 100}`); a bad one is the command line's one line (a ValueError). The
    evaluation pool (eval=, workers=) starts at the first evaluation; `close()` it, or use `with`.
    `run_dir=PATH, algorithm=NAME, params={...}`: the run directory it writes (or continues), `finish()`ed
    with the best team's held-out test.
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
        self.run = self._run(run_dir, algorithm, params)
        if self.run is not None:  # a resumed run: its counters
            c = self.run.counters
            self.evaluations, self.validation_evaluations = c["evaluations"], c["validation_evaluations"]
            self.generation = c["generation"]

    def _run(self, run_dir, algorithm, params):
        """The run directory's writer (None without run_dir); one line, nothing written, on a bad name."""
        if run_dir is None:
            if algorithm is not None or params is not None:
                raise ValueError(
                    f"algorithm={algorithm!r} and params= are not allowed without run_dir=: they name the "
                    "run directory's algorithm"
                )
            return None
        if algorithm is None:
            raise ValueError(
                "run_dir= needs algorithm=: the name the run is reported under (lower case, e.g. 'my-es')"
            )
        from cone_mj.experiment.problem_run import ProblemRun

        return ProblemRun(run_dir, self.plan, algorithm, params, self.budget)

    @property
    def team_shape(self) -> tuple[int, int]:
        """One team: (n_predators, genes), a predator's genes named by `gene_names`."""
        return (self.n_predators, self.genes)

    @property
    def budget_left(self) -> int:
        return self.budget - self.evaluations

    def training_seeds(self, n: int, generation: int | None = None) -> np.ndarray:
        """The evaluation seeds (start positions, noise) of `n` teams in a generation (default the current
        one): a built-in method's first batch of that generation, one shared seed under shared_starts."""
        g = self.generation if generation is None else int(generation)
        if self.plan.params.shared_starts:
            return np.repeat(evaluation_seeds(self.seed, g, 0, 1), n)
        return evaluation_seeds(self.seed, g, 0, n)

    def evaluate(self, teams) -> np.ndarray:
        """The team fitness (n,) of teams (n, n_predators, genes) on this generation's training starts,
        counted against the budget; then the next generation. Past the budget: a ValueError, nothing
        evaluated."""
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
        """A team's score as the built-ins choose their best team by: its mean team fitness on the run's
        validation lifetimes (core/seeds.validation_seeds; not counted against the budget)."""
        return float(np.mean(self._validation(self._team(team)).team_fitness))

    def _validation(self, team: np.ndarray):
        seeds = validation_seeds(self.seed, self.plan.params.validation_lifetimes)
        if not len(seeds):
            raise ValueError("validation is off (method.params.validation_lifetimes=0): nothing to score on")
        result = self._evaluate(np.repeat(team[None], len(seeds), axis=0), seeds, "validation (problem)")
        self.validation_evaluations += len(seeds)
        return result

    def score(self, team) -> dict:
        """A team's held-out scoring, summary.json's `test`: fitness, capture fitness and the lifetimes with a
        capture on the run's TEST_LIFETIMES held-out lifetimes (core/seeds.heldout_seeds)."""
        from cone_mj.experiment.summary import team_test

        return team_test(self.plan, self._team(team))  # the runner's own held-out test of a run's best team

    @property
    def best_team(self) -> np.ndarray | None:
        """The run's best team so far (run_dir= only): the candidate with the best validation score."""
        return None if self.run is None else self.run.best_team

    def save_state(self, state: dict) -> None:
        """Save the algorithm's state (numpy arrays of numbers and JSON values, no pickle) with the Problem's
        counters and best team: where a killed run resumes (`load_state()` of a Problem on its run_dir)."""
        self._needs_run("save_state").save_state(state)

    def load_state(self) -> dict | None:
        """The algorithm's state of the checkpoint the run resumed from; None in a new run."""
        return self._needs_run("load_state").state

    def finish(self) -> dict:
        """Write best_team.npz and summary.json (the best team's held-out `test`) and release the run
        directory; the summary."""
        run = self._needs_run("finish")
        if run.best_team is None:
            raise ValueError("finish() is not allowed before an evaluate(): there is no best team to test")
        return run.finish(self.score(run.best_team))

    def _needs_run(self, call: str):
        if self.run is None:
            raise ValueError(f"{call}() is not allowed without run_dir=: there is no run directory")
        return self.run

    def checked(self, teams) -> np.ndarray:
        """Teams as float64 (n, n_predators, genes), each gene finite; one line naming the value otherwise."""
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
        """Stop the evaluation pool (a later evaluation starts it again); with run_dir=, release the run
        directory: a new Problem on it continues the run."""
        if self.run is not None:
            self.run.close()
        if self._pool is not None:
            self._pool.close()
            self._pool = None

    def __enter__(self) -> Problem:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
