"""The public ask/tell protocol: every method implements it, a built-in driven through it is the same method
the runner drives, and a `Strategy` runs as a method (its teams, fitness and state) with one-line errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cone_mj.evo import AskTell, Strategy, StrategyParams, make_method, registry
from cone_mj.evo.strategy_method import as_method
from tests.evo.helpers import ScriptedEvaluator, run_generation

N = 2
SMALL = dict(n_predators=N, population_size=24, validation_lifetimes=0)


def equal_states(a: dict, b: dict) -> bool:
    if set(a) != set(b):
        return False
    return all(np.array_equal(a[k], b[k]) if isinstance(a[k], np.ndarray) else a[k] == b[k] for k in a)


@pytest.mark.parametrize("name", ["cne", "ccga", "mesp", "cone"])
def test_a_built_in_told_through_ask_and_tell_is_the_method_the_runner_drives(name):
    """Three generations through ask()/tell(EvalResult) leave the state three runner generations leave."""
    runner, public = (make_method(name, seed=3, **SMALL) for _ in range(2))
    ev = ScriptedEvaluator(N)
    for _ in range(3):
        run_generation(runner, ev)
    told = 0
    while public.state.generation < 3:
        teams = public.ask()
        public.tell(ev.evaluate(teams, None))
        told += 1
    assert told >= 3 and public.last_record["generation"] == 2
    assert equal_states(runner.state_dict(), public.state_dict())
    assert np.array_equal(public.best_team, runner.state.run_best_team)


def test_every_registered_method_implements_the_protocol():
    for name in registry.method_names():
        method = make_method(name, seed=0, **SMALL)
        assert isinstance(method, AskTell), name
        teams = method.ask()
        assert teams.ndim == 3 and teams.shape[1:] == (N, method.params.controller_genes), name


def test_team_fitness_alone_is_told_and_a_public_loop_resumes_exactly():
    """tell(team fitness) breeds the generation; state_dict() between generations resumes the loop exactly."""

    def loop(method, generations):
        while method.state.generation < generations:
            teams = method.ask()
            method.tell(teams.sum(axis=(1, 2)))

    whole = make_method("ccga", seed=5, **SMALL)
    loop(whole, 4)
    first = make_method("ccga", seed=5, **SMALL)
    loop(first, 2)
    resumed = make_method("ccga", seed=5, **SMALL)
    resumed.load_state_dict(first.state_dict())
    loop(resumed, 4)
    assert equal_states(whole.state_dict(), resumed.state_dict())


@pytest.mark.parametrize(
    "fitness, message",
    [
        (
            np.zeros(5),
            "fitness of shape (5,) is not allowed: give (24,) or (24, 2), one value per team asked",
        ),
        (np.full(24, np.nan), "fitness nan is not allowed: every value must be finite"),
        (np.array(["a"] * 24), "fitness of dtype <U1 is not allowed: give numbers"),
    ],
)
def test_bad_fitness_is_one_line_and_changes_nothing(fitness, message):
    method = make_method("cne", seed=0, **SMALL)
    method.ask()
    with pytest.raises(ValueError) as e:
        method.tell(fitness)
    assert str(e.value) == message
    method.tell(np.ones(24))  # the batch is still the one to tell
    assert method.state.generation == 1


def test_ask_and_tell_out_of_turn_are_refused():
    method = make_method("cne", seed=0, **SMALL)
    with pytest.raises(RuntimeError, match=r"tell\(\) without a pending ask\(\)"):
        method.tell(np.ones(24))
    method.ask()
    with pytest.raises(
        RuntimeError, match=r"tell\(\) the fitness of the previous ask\(\) before asking again"
    ):
        method.ask()


@dataclasses.dataclass(frozen=True)
class HillParams(StrategyParams):
    step: float = 0.1


class Hill(Strategy):
    """A test strategy: steps around its best team, which it names as its candidate."""

    name = "test-hill"
    Params = HillParams

    def __init__(self, params, seed=0):
        super().__init__(params, seed)
        self.center = self.rng.uniform(params.init_low, params.init_high, self.team_shape)
        self.center_fitness = -np.inf
        self.told = []

    def ask(self):
        self.teams = self.center + self.rng.normal(0, self.params.step, (self.batch_size, *self.team_shape))
        return self.teams

    def tell(self, fitness):
        self.told.append(len(fitness))
        i = int(np.argmax(fitness))
        if fitness[i] > self.center_fitness:
            self.center, self.center_fitness = self.teams[i], float(fitness[i])
            self.best_team = self.center.copy()


def test_a_strategy_runs_as_a_method_with_its_best_team_as_candidate_and_resumes_exactly():
    cls = as_method(Hill)
    assert cls.name == "test-hill" and cls.Params is HillParams and HillParams.method == "test-hill"
    ev = ScriptedEvaluator(N)
    whole = cls(seed=2, **SMALL)
    for _ in range(4):
        record, phases = run_generation(whole, ev)
    assert phases == ["teams"] and whole.strategy.told == [24] * 4
    assert np.array_equal(whole.state.best_team, whole.strategy.best_team)
    assert record["best_fitness"] == whole.strategy.center_fitness
    half = cls(seed=2, **SMALL)
    for _ in range(2):
        run_generation(half, ev)
    resumed = cls(seed=2, **SMALL)
    resumed.load_state_dict(half.state_dict())
    for _ in range(2):
        run_generation(resumed, ev)
    assert equal_states(whole.state_dict(), resumed.state_dict())


def test_trials_evaluate_a_strategys_teams_again_and_tell_it_once():
    method = as_method(Hill)(seed=0, trials=2, **SMALL)
    request = method.ask_batch()
    assert len(request.teams) == 48 and np.array_equal(request.teams[:24], request.teams[24:])
    method.tell_batch(ScriptedEvaluator(N).evaluate(request.teams, request.seeds))
    assert method.strategy.told == [24]


def test_a_strategy_asking_bad_teams_is_one_line():
    class Bad(Hill):
        name = "test-bad"

        def ask(self):
            return np.zeros((3, N, 5))

    method = as_method(Bad)(seed=0, **SMALL)
    with pytest.raises(ValueError) as e:
        method.ask_batch()
    assert str(e.value) == (
        "test-bad: ask() gave teams of shape (3, 2, 5) and dtype float64; it must give floats of shape "
        "(n, 2, 144), n >= 1"
    )
