"""Every method spends the same evaluations per generation (Sect. 3.8), within 2 %, and `trials` evaluates
each genotype that many times with fresh partners, counted in the budget."""

import numpy as np
import pytest

from cone_mj.evo import make_method, method_names
from cone_mj.tasks.registry import TEAM_TYPES
from tests.evo.helpers import ScriptedEvaluator, run_generation


@pytest.mark.parametrize("team_type", [1, 2, 5, 10])
def test_every_method_spends_the_same_evaluations_per_generation(team_type):
    n = TEAM_TYPES[team_type][0]
    spent = {}
    for name in method_names():
        method = make_method(name, seed=0, n_predators=n)
        record, _ = run_generation(method, ScriptedEvaluator(n))
        assert record["evaluations"] == method.params.evaluations_per_generation, name
        spent[name] = record["evaluations"]
    assert max(spent.values()) <= 1.02 * min(spent.values()), spent


@pytest.mark.parametrize("name", ["cne", "ccga", "mesp", "cone"])
def test_trials_evaluate_each_genotype_with_fresh_partners_and_average(name):
    one = make_method(name, seed=1, n_predators=3, population_size=48)
    three = make_method(name, seed=1, n_predators=3, population_size=48, trials=3)
    calls = []

    def fitness(teams, seeds, call):  # a team score: every predator's fitness depends on its partners
        calls.append(len(teams))
        return np.repeat(teams.sum(axis=(1, 2))[:, None], 3, axis=1)

    r1, _ = run_generation(one, ScriptedEvaluator(3, fitness))
    first = calls[0]
    calls.clear()
    r3, _ = run_generation(three, ScriptedEvaluator(3, fitness))
    assert calls[0] == 3 * first  # three trials of every genotype in one batch
    assert r3["evaluations"] == three.params.evaluations_per_generation == r1["evaluations"] + 2 * first
    assert np.isfinite(three.state.fitness).all()
    if name != "cne":  # fresh random partners: the averaged fitness differs from a single trial's
        assert not np.allclose(three.state.fitness, one.state.fitness)


def test_trials_shrink_the_default_populations_to_keep_the_budget():
    for name in method_names():
        base = make_method(name, n_predators=3).params.evaluations_per_generation
        assert (
            abs(make_method(name, n_predators=3, trials=3).params.evaluations_per_generation - base)
            <= 0.05 * base
        )


@pytest.mark.parametrize("trials", [0, -1, 1.5, True, "2"])
def test_trials_must_be_a_positive_integer(trials):
    with pytest.raises(
        ValueError, match=f"trials={trials!r} is not allowed: it must be an integer in 1-1000"
    ):
        make_method("cone", n_predators=2, trials=trials)


@pytest.mark.parametrize("name", ["cne", "ccga", "mesp", "cone", "cone-4"])
def test_a_budget_share_is_the_scaled_default_size_computed_as_the_params_are_built(name):
    """make_params builds a method's Params once, no Method and no arrays: population_size=BudgetShare(scale)
    is the method's share of the budget at that scale (None: at 1), the Params a Method of that size gets."""
    from cone_mj.evo.params import BudgetShare
    from cone_mj.evo.registry import get, make_params

    entry = get(name)
    for scale in (0.05, 0.25, 1.0):
        params = make_params(name, n_predators=3, population_size=BudgetShare(scale), trials=2)
        probe = entry.Params(n_predators=3, trials=2, **entry.fixed)
        assert params.population_size == probe.population_for(scale)
        size = params.population_size
        assert params == make_method(name, seed=0, n_predators=3, population_size=size, trials=2).params
    assert make_params(name, n_predators=3) == make_params(name, n_predators=3, population_size=BudgetShare())


def test_make_params_refuses_what_the_name_fixes():
    from cone_mj.evo.registry import make_params

    with pytest.raises(ValueError, match="cone-1 fixes use_gdm; do not override it"):
        make_params("cone-1", n_predators=2, use_gdm=True)
    assert make_params("cone-1", n_predators=2, use_gdm=False).use_gdm is False
