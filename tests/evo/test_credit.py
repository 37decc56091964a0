"""Credit (focal | participations) and CONE's genotype distance (pairwise | centroid), against direct
computation."""

from __future__ import annotations

import numpy as np
import pytest

from cone_mj.core.layout import controller_to_neurons
from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
from cone_mj.evo import make_method
from cone_mj.evo.regulation import candidate_distances, centroid_distance, subpopulation_distance

SMALL = {"n_predators": 3, "population_size": 24, "validation_lifetimes": 0}


class Recorder:
    """Wraps an evaluator and keeps every phase's teams and fitness, to recompute credit by hand."""

    def __init__(self, inner):
        self.inner, self.calls = inner, []

    def __call__(self, req):
        result = self.inner.evaluate(req.teams, req.seeds)
        self.calls.append((req.phase, np.asarray(req.teams).copy(), np.asarray(result.fitness).copy()))
        return result


def _evaluated(name, seed=3, **params):
    """A method after one generation's evaluation (before breeding) and the phases it asked for."""
    m = make_method(name, seed=seed, **{**SMALL, **params})
    rec = Recorder(SyntheticTeamEvaluator(n_predators=3))
    while (req := m.ask_batch()) is not None:
        m.tell_batch(rec(req))
    return m, rec


def _direct_neuron_means(m, teams, fitness):
    """Mean over every team whose predator i carries neuron genotype (i, j, r) as hidden unit j."""
    n, u, size, L = m.state.genomes.shape
    neurons = controller_to_neurons(teams, u, L)  # (T, n, u, L)
    want = np.full((n, u, size), np.nan)
    for i in range(n):
        for j in range(u):
            for r in range(size):
                hits = np.all(neurons[:, i, j] == m.state.genomes[i, j, r], axis=1)
                assert hits.sum() >= 1
                want[i, j, r] = np.mean(fitness[hits, i])
    return want


@pytest.mark.parametrize("name", ["mesp", "cone"])
def test_participations_credit_a_neuron_with_the_mean_of_every_team_it_played_in(name):
    m, rec = _evaluated(
        name, credit="participations", **({"elite_evaluation": False} if name == "cone" else {})
    )
    phase, teams, fitness = rec.calls[0]
    assert phase == "genotypes"
    want = _direct_neuron_means(m, teams, fitness)
    np.testing.assert_allclose(m.state.fitness, want, rtol=1e-12)
    # and it is not the focal credit: a neuron plays in about 1 + (n u - 1) teams ... more than one
    f, _ = _evaluated(name, credit="focal", **({"elite_evaluation": False} if name == "cone" else {}))
    assert not np.allclose(f.state.fitness, m.state.fitness)


def test_focal_credit_is_the_one_team_each_neuron_was_selected_for():
    m, rec = _evaluated("mesp", credit="focal")
    _, teams, fitness = rec.calls[0]
    n, u, size, _ = m.state.genomes.shape
    t = np.arange(n * u * size)
    np.testing.assert_array_equal(m.state.fitness.ravel(), fitness[t, t // (u * size)])


def test_focal_is_the_default_and_changes_nothing():
    a, _ = _evaluated("cone")
    b, _ = _evaluated("cone", credit="focal")
    np.testing.assert_array_equal(a.state.fitness, b.state.fitness)
    assert a.params.credit == "focal" and a.params.gdm == "pairwise"


def test_cone_elite_evaluation_still_overwrites_participation_credit():
    m, rec = _evaluated("cone", credit="participations")
    (_, _, f0), (phase, _, f1) = rec.calls
    assert phase == "elites"
    idx = m._idx  # (E, n, u): team k's elites
    for k in range(idx.shape[0]):
        for i in range(idx.shape[1]):
            for j in range(idx.shape[2]):
                assert m.state.fitness[i, j, idx[k, i, j]] == f1[k, i]


def test_ccga_participations_credit_each_controller_with_its_teams_mean():
    m, rec = _evaluated("ccga", credit="participations", elite_evaluation=False)
    _, teams, fitness = rec.calls[0]
    n, size, _ = m.state.genomes.shape
    for i in range(n):
        for r in range(size):
            hits = np.all(teams[:, i] == m.state.genomes[i, r], axis=1)
            assert hits.sum() >= 1
            assert m.state.fitness[i, r] == pytest.approx(fitness[hits, i].mean(), rel=1e-12)


def test_participations_pool_every_trial():
    m, rec = _evaluated("ccga", credit="participations", elite_evaluation=False, trials=2)
    _, teams, fitness = rec.calls[0]
    n, size, _ = m.state.genomes.shape
    hits = np.all(teams[:, 0] == m.state.genomes[0, 0], axis=1)
    assert hits.sum() >= 2  # focal in both trials
    assert m.state.fitness[0, 0] == pytest.approx(fitness[hits, 0].mean(), rel=1e-12)


@pytest.mark.parametrize("name", ["mesp", "cone", "ccga"])
def test_participations_runs_are_deterministic_and_resume_exactly(name):
    ev = SyntheticTeamEvaluator(n_predators=3)
    a = make_method(name, seed=1, credit="participations", **SMALL)
    for _ in range(3):
        a.step(ev.evaluate)
    b = make_method(name, seed=1, credit="participations", **SMALL)
    b.step(ev.evaluate)
    c = make_method(name, seed=1, credit="participations", **SMALL)
    c.load_state_dict(b.state_dict())
    for _ in range(2):
        c.step(ev.evaluate)
    np.testing.assert_array_equal(a.state.genomes, c.state.genomes)


def test_bad_credit_and_gdm_are_one_line_naming_the_allowed_values():
    with pytest.raises(ValueError, match=r"credit='foo' is not allowed: .*focal, participations"):
        make_method("mesp", credit="foo", **SMALL)
    with pytest.raises(ValueError, match=r"gdm='foo' is not allowed: .*pairwise, centroid"):
        make_method("cone", gdm="foo", **SMALL)
    with pytest.raises(ValueError, match="credit is not allowed for cne: CNE has no partners"):
        make_method("cne", credit="participations", n_predators=3, population_size=24)


def test_centroid_distance_equals_a_direct_computation_and_is_zero_for_copies():
    rng = np.random.default_rng(0)
    a, b = rng.uniform(-1, 1, (8, 24)), rng.uniform(-1, 1, (8, 24))
    assert centroid_distance(a, b) == pytest.approx(np.mean(np.abs(a.mean(0) - b.mean(0))), rel=1e-12)
    assert centroid_distance(a, a.copy()) == 0.0
    assert centroid_distance(a, a[::-1]) == pytest.approx(0.0, abs=1e-15)  # order within a sub-population
    # pairwise has a floor at the sub-populations' own spread (about 2/3 for U[-1, 1]); centroid does not
    assert subpopulation_distance(a, a) > 0.5
    assert centroid_distance(a, b) < 0.35


def test_candidate_distances_use_the_chosen_gdm():
    rng = np.random.default_rng(1)
    elites = rng.uniform(0, 1, (2, 6, 4, 24))
    pw = candidate_distances(elites, [(0, 1)])
    ce = candidate_distances(elites, [(0, 1)], "centroid")
    assert pw[0][1:] == ce[0][1:] == (0, 0, 1, 0)
    assert pw[0][0] == pytest.approx(subpopulation_distance(elites[0, 0], elites[1, 0]))
    assert ce[0][0] == pytest.approx(centroid_distance(elites[0, 0], elites[1, 0]))


def test_cone_records_the_distance_floor_every_generation():
    ev = SyntheticTeamEvaluator(n_predators=3)
    for gdm in ("pairwise", "centroid"):
        m = make_method("cone", seed=0, gdm=gdm, **SMALL)
        rec = m.step(ev.evaluate)
        assert rec["gdm_floor"] is not None and rec["gdm_floor"] >= 0
        if rec["gdm_min"] is not None:
            assert rec["gdm_floor"] <= rec["gdm_min"]
    # with elites of 5 the pairwise floor under U[0, 1] genes is about 1/3; the centroid floor is far below it
    big = {**SMALL, "population_size": 120}
    pw = make_method("cone", seed=0, **big).step(ev.evaluate)["gdm_floor"]
    ce = make_method("cone", seed=0, gdm="centroid", **big).step(ev.evaluate)["gdm_floor"]
    assert pw > 0.25
    assert ce < pw


def test_states_saved_before_credit_and_gdm_load_as_focal_and_pairwise():
    ev = SyntheticTeamEvaluator(n_predators=3)
    m = make_method("cone", seed=0, **SMALL)
    m.step(ev.evaluate)
    d = m.state_dict()
    del d["params"]["credit"], d["params"]["gdm"]
    fresh = make_method("cone", seed=0, **SMALL)
    fresh.load_state_dict(d)
    np.testing.assert_array_equal(fresh.state.genomes, m.state.genomes)
    changed = make_method("cone", seed=0, credit="participations", **SMALL)
    with pytest.raises(ValueError, match="credit"):
        changed.load_state_dict(d)
