"""The genome layout (hidden_units x neuron_genes) is a parameter of every method: the
predator's 6 x 24 = 144 by default, the prey's 5 x 10 = 50 (Sect. 3.5.1) for CONE."""

import numpy as np
import pytest

from cone_mj.core.layout import controller_to_neurons, neurons_to_controller
from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
from cone_mj.evo import ALGORITHMS, CONE, METHOD_NAMES, make_method, train
from tests.evo.helpers import ScriptedEvaluator, run_generation
from tests.state_roundtrip import save_load

PREY = {"hidden_units": 5, "neuron_genes": 10}


class ShapeRecorder:
    """Wraps an evaluator and records the shape of every batch of teams it is asked for."""

    def __init__(self, evaluator):
        self.evaluator, self.n_predators, self.shapes = evaluator, evaluator.n_predators, []

    def evaluate(self, teams, seeds):
        self.shapes.append(np.shape(teams))
        return self.evaluator.evaluate(teams, seeds)


def test_cone_evolves_the_prey_layout():
    """CONE with one population of the prey's 5 neurons x 10 genes learns a 50-gene task."""
    task = ShapeRecorder(SyntheticTeamEvaluator(n_predators=1, n_epochs=2, n_iterations=12, genes=50))
    method = CONE(seed=2, n_predators=1, population_size=100, **PREY)
    assert method.params.controller_genes == 50 and method.params.subpopulations == 5
    assert method.state.genomes.shape == (1, 5, 20, 10)  # 100 // 5 = 20 neurons per sub-population
    result = train(method, task, 15)
    best = [r["best_fitness"] for r in result.history]
    assert np.mean(best[-3:]) > best[0] + 0.2, best
    assert result.best_fitness == max(r["validation_fitness"] for r in result.history)
    assert task.shapes and all(s[1:] == (1, 50) for s in task.shapes), task.shapes
    # genotypes, then E = floor(0.25 x 20) elite teams (also 5: the candidate on 5 validation lifetimes)
    assert {s[0] for s in task.shapes} == {5 * 20, 5}
    assert result.best_team.shape == (1, 50)
    assert result.history[0]["evaluations"] == 5 * 20 + 5


@pytest.mark.parametrize("name", METHOD_NAMES)
def test_every_method_takes_the_layout(name):
    ev = ShapeRecorder(ScriptedEvaluator(2))
    m = make_method(name, seed=0, n_predators=2, population_size=40, **PREY)
    record, _ = run_generation(m, ev)
    assert ev.shapes and all(s[1:] == (2, 50) for s in ev.shapes)
    assert m.state.best_team.shape == (2, 50)
    if not m.params.neuron_subpopulations:  # controller genotypes (CNE, CCGA)
        assert m.params.subpopulations == 1 and m.state.genomes.shape[-1] == 50
    else:  # neuron genotypes (MESP, CONE): a sub-population per hidden unit
        assert m.params.subpopulations == 5 and m.state.genomes.shape == (2, 5, 8, 10)
        assert record["evaluations"] in (2 * 5 * 8, 2 * 5 * 8 + 2)
    assert record["evaluations"] == m.params.evaluations_per_generation


def test_defaults_are_the_predator_layout():
    for name in ALGORITHMS:
        p = make_method(name, n_predators=2).params
        assert (p.hidden_units, p.neuron_genes, p.controller_genes) == (6, 24, 144)
    assert make_method("mesp", n_predators=2).params.subpopulations == 6
    assert make_method("ccga", n_predators=2).params.subpopulations == 1
    assert make_method("mesp", n_predators=2).params.neuron_subpopulations  # the built-ins' genotypes
    assert not make_method("cne", n_predators=2).params.neuron_subpopulations
    # CCGA matches CONE's elite evaluation count, floor(f x (P // hidden_units))
    assert make_method("ccga", n_predators=2, population_size=300).params.elite_evaluations == 12
    assert make_method("ccga", n_predators=2, population_size=300, **PREY).params.elite_evaluations == 15


def test_genome_helpers_take_the_layout():
    g = np.arange(2 * 50.0).reshape(2, 50)
    neurons = controller_to_neurons(g, 5, 10)
    assert neurons.shape == (2, 5, 10)
    np.testing.assert_array_equal(neurons[1, 3], g[1, 30:40])  # neuron k at genes [10k, 10k + 10)
    np.testing.assert_array_equal(neurons_to_controller(neurons, 5, 10), g)
    assert controller_to_neurons(np.zeros(144)).shape == (6, 24)
    with pytest.raises(ValueError, match="must end in 50 genes"):
        controller_to_neurons(np.zeros(144), 5, 10)


def test_prey_layout_resumes_exactly():
    task = SyntheticTeamEvaluator(n_predators=1, genes=50)
    a = CONE(seed=4, n_predators=1, population_size=40, **PREY)
    train(a, task, 2)
    saved = save_load(a.state_dict())
    rest_a = train(a, task, 2)
    b = CONE(seed=0, n_predators=1, population_size=40, **PREY)
    b.load_state_dict(saved)
    rest_b = train(b, task, 2)
    assert [r["best_fitness"] for r in rest_a.history] == [r["best_fitness"] for r in rest_b.history]
    np.testing.assert_array_equal(a.state.genomes, b.state.genomes)
    with pytest.raises(ValueError, match="different parameters: hidden_units, neuron_genes"):
        CONE(n_predators=1, population_size=40).load_state_dict(saved)


def test_state_saved_without_layout_fields_still_loads():
    """A checkpoint written before the layout parameters existed has the default layout."""
    a = make_method("mesp", seed=1, n_predators=2, population_size=48)
    state = a.state_dict()
    state["params"] = {k: v for k, v in state["params"].items() if k not in ("hidden_units", "neuron_genes")}
    make_method("mesp", n_predators=2, population_size=48).load_state_dict(state)
    with pytest.raises(ValueError, match="different parameters: hidden_units, neuron_genes"):
        make_method("mesp", n_predators=2, population_size=48, **PREY).load_state_dict(state)


@pytest.mark.parametrize("field", ["hidden_units", "neuron_genes"])
@pytest.mark.parametrize("value", [0, -3, 2.5, True, "6", None])
def test_bad_layout_is_one_clear_line(field, value):
    for name in ("cne", "ccga", "mesp", "cone"):
        with pytest.raises(ValueError) as e:
            make_method(name, n_predators=2, **{field: value})
        msg = str(e.value)
        assert "\n" not in msg
        assert msg == f"{field}={value!r} is not allowed: it must be an integer >= 1"


def test_layout_too_small_for_crossover():
    with pytest.raises(ValueError) as e:
        make_method("cone", n_predators=2, neuron_genes=1)
    assert "\n" not in str(e.value)
    assert str(e.value) == (
        "hidden_units=6, neuron_genes=1 is not allowed for cone: a neuron genotype needs >= 2 genes for "
        "one-point crossover"
    )
    with pytest.raises(
        ValueError, match="hidden_units=1, neuron_genes=1 is not allowed for cne: a controller"
    ):
        make_method("cne", n_predators=2, hidden_units=1, neuron_genes=1)
    make_method("cne", n_predators=2, population_size=8, hidden_units=6, neuron_genes=1)  # 6-gene controllers


def test_elite_check_names_the_subpopulation_count():
    with pytest.raises(ValueError) as e:
        make_method("mesp", n_predators=2, population_size=15, **PREY)  # 5 sub-populations of 3
    assert "(sub-populations of 3 = 15 // 5)" in str(e.value) and "population_size >= 20" in str(e.value)
    make_method("mesp", n_predators=2, population_size=20, **PREY)


def test_synthetic_evaluator_checks_genes():
    task = SyntheticTeamEvaluator(n_predators=1, genes=50)
    with pytest.raises(ValueError, match=r"teams must be \(n_teams, 1, 50\)"):
        task.evaluate(np.zeros((2, 1, 144)), np.arange(2, dtype=np.uint64))
    with pytest.raises(ValueError, match="genes=0 is not allowed"):
        SyntheticTeamEvaluator(genes=0)
