"""CONE mechanics on hand-built inputs: SDM, GDM, threshold adaptation, recombination
between populations, elite controller evaluation and the CONE-1..4 switches."""

import numpy as np
import pytest

from cone_mj.evo import make_method
from cone_mj.evo.regulation import (
    adapt_gst,
    adapt_sst,
    candidate_distances,
    elite_portions,
    fitness_stagnated,
    gdm_match,
    sdm_candidates,
    subpopulation_distance,
    trend,
)
from tests.evo.helpers import ScriptedEvaluator, run_generation

# --- SDM -----------------------------------------------------------------------------------


def test_sdm_pairs_only_specialized_same_label_close_s():
    S = [0.10, 0.20, 0.15, 0.45, 0.80, 0.12]
    labels = [2, 2, 3, 2, 2, 2]
    spec = [s < 0.5 for s in S]
    pairs = sdm_candidates(S, labels, spec, sst=0.2)
    # 2 has another label, 4 is not specialized, 3 is farther than 0.2 in S from every other population
    assert pairs == [(0, 1), (0, 5), (1, 5)]
    assert sdm_candidates(S, labels, spec, sst=0.1) == [(0, 5), (1, 5)]  # |0.1 - 0.2| = 0.1 is not < 0.1
    assert sdm_candidates(S, labels, spec, sst=0.0) == []
    assert (0, 3) in sdm_candidates(S, labels, spec, sst=0.5)


# --- GDM -----------------------------------------------------------------------------------


def test_subpopulation_distance_is_the_average_weight_difference():
    """Mean over every pair of elite genotypes of the mean absolute gene difference, on the genes' scale."""
    a = np.array([np.zeros(24), np.full(24, 2.0)])  # elite of 2
    b = np.array([np.ones(24)])
    assert subpopulation_distance(a, b) == pytest.approx(1.0)  # |0 - 1| and |2 - 1|
    assert subpopulation_distance(
        np.zeros((1, 24)), np.r_[np.full(12, 4.0), np.zeros(12)][None]
    ) == pytest.approx(2.0)
    assert subpopulation_distance(np.full((3, 24), -10.0), np.full((2, 24), 10.0)) == pytest.approx(20.0)


def test_two_independent_uniform_populations_lie_one_third_apart():
    """E|X - Y| = 1/3 for independent X, Y ~ U[0, 1]: the paper's GST in U[0, 1] is on this scale."""
    rng = np.random.default_rng(0)
    d = subpopulation_distance(rng.uniform(size=(50, 24)), rng.uniform(size=(50, 24)))
    assert d == pytest.approx(1 / 3, abs=0.01)


def test_elite_portions_take_the_fittest_genotypes_of_each_subpopulation():
    genomes = np.arange(2 * 6 * 4 * 3, dtype=float).reshape(2, 6, 4, 3)
    fitness = np.tile(np.array([0.0, 3.0, 1.0, 2.0]), (2, 6, 1))  # elite of 2: genotypes 1 and 3
    np.testing.assert_array_equal(elite_portions(genomes, fitness, 2), genomes[:, :, [1, 3]])


def _elites(values):
    """(n, u, 1, 24) elites with every gene of sub-population (i, a) = values[i][a]."""
    return np.repeat(np.asarray(values, dtype=float)[:, :, None, None], 24, axis=3)


def test_gdm_greedy_matching_by_ascending_distance():
    edges = candidate_distances(_elites([[0.0, 5.0, 9.0], [8.4, 0.2, 5.5]]), [(0, 1)])
    matched = gdm_match(edges)
    assert [m[:4] for m in matched] == [(0, 0, 1, 1), (0, 1, 1, 2), (0, 2, 1, 0)]
    np.testing.assert_allclose([m[4] for m in matched], [0.2, 0.5, 0.6])
    assert [m[:4] for m in gdm_match(edges, gst=0.56)] == [(0, 0, 1, 1), (0, 1, 1, 2)]
    assert gdm_match(edges, gst=0.2) == []  # distance must be < GST
    assert gdm_match(candidate_distances(_elites([[0.0], [1.0]]), [])) == []


def test_gdm_uses_each_subpopulation_once():
    """Greedy over all candidate pairs: (2,0) is closest to both (0,0) and (1,0) but pairs once."""
    matched = gdm_match(
        candidate_distances(_elites([[0.0, 3.0], [0.1, 7.0], [0.04, 5.0]]), [(0, 1), (0, 2), (1, 2)])
    )
    assert matched[0][:4] == (0, 0, 2, 0)
    ends = [(i, a) for i, a, _, _, _ in matched] + [(j, b) for _, _, j, b, _ in matched]
    assert len(ends) == len(set(ends))
    distances = [m[4] for m in matched]
    assert distances == sorted(distances)


# --- adaptation -------------------------------------------------------------------------------


def test_stagnation_and_trend():
    assert fitness_stagnated([[1, 1], [2, 1], [3, 1]])  # population 1 has not progressed
    assert not fitness_stagnated([[1, 1], [2, 1], [3, 1.5]])
    assert fitness_stagnated([[3.0], [2.0], [2.5]])  # fell and did not recover
    assert trend([0, 1, 2, 3]) == pytest.approx(1.0) and trend([2, 2, 2]) == 0.0
    np.testing.assert_allclose(trend([[0, 3], [1, 2], [2, 1]]), [1.0, -1.0])


STAGNANT = np.ones((11, 2))
PROGRESS = np.arange(22.0).reshape(11, 2)


def test_gst_rules():
    """Stagnation + more recombinations -> GST down; + flat or fewer -> GST up; progress -> unchanged."""
    assert adapt_gst(0.5, STAGNANT, np.arange(11), 0.05) == pytest.approx(0.45)
    assert adapt_gst(0.5, STAGNANT, np.full(11, 3), 0.05) == pytest.approx(0.55)
    assert adapt_gst(0.5, STAGNANT, np.arange(11)[::-1], 0.05) == pytest.approx(0.55)
    assert adapt_gst(0.5, PROGRESS, np.arange(11), 0.05) == 0.5
    assert adapt_gst(0.98, STAGNANT, np.zeros(11), 0.05) == 1.0  # clipped
    assert adapt_gst(0.01, STAGNANT, np.arange(11), 0.05) == 0.0


def test_sst_rules():
    """Stagnation + S of a fittest controller rose -> SST down; fell -> up; flat -> unchanged."""
    rising = np.c_[np.linspace(0.1, 0.4, 11), np.full(11, 0.3)]
    falling = rising[::-1]
    flat = np.full((11, 2), 0.3)
    assert adapt_sst(0.5, STAGNANT, rising, 0.05) == pytest.approx(0.45)
    assert adapt_sst(0.5, STAGNANT, falling, 0.05) == pytest.approx(0.55)
    assert adapt_sst(0.5, STAGNANT, flat, 0.05) == 0.5
    assert adapt_sst(0.5, PROGRESS, rising, 0.05) == 0.5
    both = np.c_[np.linspace(0.1, 0.4, 11), np.linspace(0.3, 0.2, 11)]  # +0.03 and -0.01 per generation
    assert adapt_sst(0.5, STAGNANT, both, 0.05) == pytest.approx(0.45)
    assert adapt_sst(0.02, STAGNANT, rising, 0.05) == 0.0


def test_cone_adapts_after_v_and_w_stagnant_generations():
    """Constant fitness: GST moves every V generations (window restarts), SST every W (S rising)."""
    # different labels: no recombination between (flat count)
    ev = ScriptedEvaluator(
        2, lambda t, s, c: np.zeros((len(t), 2)), switches=lambda c: [10 + c, 10 + c], labels=[1, 2]
    )
    m = make_method(
        "cone",
        n_predators=2,
        population_size=24,
        gst_window=3,
        sst_window=4,
        initial_gst=0.5,
        initial_sst=0.5,
    )
    recs = [run_generation(m, ev)[0] for _ in range(10)]
    gst = [r["gst_next"] for r in recs]
    sst = [r["sst_next"] for r in recs]
    assert all(r["n_between_recombinations"] == 0 for r in recs)
    np.testing.assert_allclose(gst, [0.5, 0.5, 0.5, 0.55, 0.55, 0.55, 0.6, 0.6, 0.6, 0.65])
    np.testing.assert_allclose(sst, [0.5, 0.5, 0.5, 0.5, 0.45, 0.45, 0.45, 0.45, 0.4, 0.4])
    assert recs[4]["sst"] == 0.5 and recs[5]["sst"] == pytest.approx(0.45)  # logged: the value used


def test_cone_does_not_adapt_while_fitness_progresses():
    ev = ScriptedEvaluator(2, lambda t, s, c: np.full((len(t), 2), float(c)), switches=lambda c: [10 + c] * 2)
    m = make_method(
        "cone",
        n_predators=2,
        population_size=24,
        gst_window=3,
        sst_window=4,
        initial_gst=0.3,
        initial_sst=0.7,
    )
    recs = [run_generation(m, ev)[0] for _ in range(10)]
    assert {r["gst_next"] for r in recs} == {0.3} and {r["sst_next"] for r in recs} == {0.7}


def test_thresholds_start_uniform():
    values = [make_method("cone", seed=s, n_predators=2, population_size=24).state.gst for s in range(40)]
    assert 0 <= min(values) and max(values) <= 1 and np.std(values) > 0.15


# --- recombination between populations ------------------------------------------------------


def _cone(name="cone", **kw):
    kw = {"n_predators": 2, "population_size": 24, "initial_gst": 1.0, "initial_sst": 0.5, **kw}
    return make_method(name, seed=0, **kw)


FAVOURABLE = {"switches": [10, 10], "labels": [2, 2]}  # both S = 0.1 (specialized), same label


def test_between_recombination_exchanges_genes_only_between_matched_subpopulations():
    m = _cone("cone-2", mutation_p=0.0, initial_gst=0.036)
    value = np.array([np.arange(6.0), np.arange(6.0) + 0.01 * np.arange(1, 7)])  # (0,a)~(1,a), d = 0.01 (a+1)
    m.state.genomes[:] = value[:, :, None, None]
    record, _ = run_generation(m, ScriptedEvaluator(2))
    assert record["between_pairs"] == [[0, 0, 1, 0], [0, 1, 1, 1], [0, 2, 1, 2]]
    g = m.state.genomes
    for a in range(6):
        for i in range(2):
            genes = set(np.unique(g[i, a]))
            if a < 3:  # matched with (1 - i, a): every child mixes both sides
                assert genes == {value[0, a], value[1, a]}
                assert all(len(np.unique(child)) == 2 for child in g[i, a])
            else:
                assert genes == {value[i, a]}


@pytest.mark.parametrize(
    "name, kw, evaluator, expected",
    [
        ("cone", {}, FAVOURABLE, 6),
        ("cone", {}, {"switches": [10, 10], "labels": [1, 2]}, 0),  # labels differ
        ("cone", {}, {"switches": [80, 80], "labels": [2, 2]}, 0),  # not specialized
        ("cone", {"initial_sst": 0.2}, {"switches": [10, 40], "labels": [2, 2]}, 0),  # |dS| = 0.3 >= SST
        ("cone", {"initial_sst": 0.35}, {"switches": [10, 40], "labels": [2, 2]}, 6),
        ("cone", {"initial_gst": 0.0}, FAVOURABLE, 0),  # GDM: no pair closer than GST = 0
        ("cone-1", {"initial_gst": 0.0}, FAVOURABLE, 6),  # no GDM: every matched pair recombines
        ("cone-1", {"initial_gst": 0.0}, {"switches": [80, 80], "labels": [2, 2]}, 0),  # SDM still on
        ("cone-2", {}, {"switches": [80, 80], "labels": [1, 2]}, 6),  # no SDM: every population pair
        ("cone-2", {"initial_gst": 0.0}, {"switches": [80, 80], "labels": [1, 2]}, 0),  # GDM still on
        ("cone-3", {}, FAVOURABLE, 0),  # neither: never between populations
        ("cone-4", {}, FAVOURABLE, 6),  # no elite evaluation, recombination unchanged
        ("mesp", {}, FAVOURABLE, 0),
    ],
)
def test_ablations_switch_off_exactly_their_part(name, kw, evaluator, expected):
    if name == "mesp":
        m = make_method("mesp", n_predators=2, population_size=24)
    else:
        m = _cone(name, **kw)
    record, phases = run_generation(m, ScriptedEvaluator(2, **evaluator))
    assert record["n_between_recombinations"] == expected
    assert phases == (["genotypes"] if name in ("cone-4", "mesp") else ["genotypes", "elites"])


# --- elite controller evaluation ---------------------------------------------------------------


def test_elite_evaluation_builds_ranked_controllers_and_overwrites_fitness():
    m = make_method("cone", seed=2, n_predators=2, population_size=48)  # sub-populations of 8, elite 2
    ev = ScriptedEvaluator(
        2,
        lambda t, s, c: (
            np.random.default_rng(c).uniform(size=(len(t), 2))
            if c == 0
            else 100 + 10 * np.arange(len(t))[:, None] + np.arange(2)[None, :]
        ),
    )
    req = m.ask_batch()
    m.tell_batch(ev.evaluate(req.teams, req.seeds))
    before = m.state.fitness.copy()
    ranked = np.argsort(-before, axis=2, kind="stable")
    elite_req = m.ask_batch()
    assert elite_req.phase == "elites" and elite_req.teams.shape == (2, 2, 144)
    for k in range(2):
        for p in range(2):
            expect = np.stack([m.state.genomes[p, j, ranked[p, j, k]] for j in range(6)]).reshape(144)
            np.testing.assert_array_equal(elite_req.teams[k, p], expect)
    m.tell_batch(ev.evaluate(elite_req.teams, elite_req.seeds))
    after = m.state.fitness
    for p in range(2):
        for j in range(6):
            assert after[p, j, ranked[p, j, 0]] == 100 + p and after[p, j, ranked[p, j, 1]] == 110 + p
            rest = ranked[p, j, 2:]
            np.testing.assert_array_equal(after[p, j, rest], before[p, j, rest])  # non-elite untouched
    assert m.ask_batch() is None
    record = m.advance()
    assert record["best_fitness"] == pytest.approx(110.5)  # the better elite team (k = 1)
    assert record["pop_best_fitness"] == [110.0, 111.0]


# --- regulation over a run ---------------------------------------------------------------------


def test_regulation_neither_saturates_nor_stays_shut_and_every_ablation_changes_the_recombinations():
    """30 generations, 3 populations (validation task 3's team): CONE recombines between populations in
    some generations and not in others, never the maximum (9 pairs) every time; CONE-1..4, on the same
    seed, each give another recombination log (each switches off a part that acts)."""
    from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
    from cone_mj.evo import train

    task = SyntheticTeamEvaluator(n_predators=3, n_epochs=1, n_iterations=20)
    logs = {}
    for name in ("cone", "cone-1", "cone-2", "cone-3", "cone-4"):
        history = train(make_method(name, seed=0, n_predators=3, population_size=48), task, 30).history
        logs[name] = [h["between_pairs"] for h in history]
    counts = [len(pairs) for pairs in logs["cone"]]
    assert 0 < sum(counts) and 0 in counts and max(counts) < 9, counts
    for name in ("cone-1", "cone-2", "cone-3", "cone-4"):
        assert logs[name] != logs["cone"], name
    assert all(pairs == [] for pairs in logs["cone-3"])
