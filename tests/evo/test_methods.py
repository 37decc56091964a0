"""Every method: learns the synthetic team task, counts evaluations as the paper's
procedure implies, batches one evaluate() call per phase, credits per-predator
fitness, is deterministic and resumes exactly from a pickle-free state."""

import json

import numpy as np
import pytest

from cone_mj.core.seeds import evaluation_seeds
from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
from cone_mj.evo import ALGORITHMS, METHOD_NAMES, default_population_size, make_method, train
from tests.evo.helpers import ScriptedEvaluator, run_generation
from tests.state_roundtrip import save_load

N, P = 3, 60  # 3 predators, 60 genotypes per population: sub-populations of 10, elite 2 (CCGA elite 15)
# the paper's procedure for the built-in methods (every registered method: test_registries.py)
EXPECTED_EVALS = {
    "cne": P,  # one homogeneous team per genotype
    "ccga": N * P + 2,  # every genotype + as many elite re-evaluations as CONE (Sect. 3.7)
    "mesp": N * 6 * 10,  # every neuron genotype
    "cone": N * 6 * 10 + 2,  # every neuron genotype + one team per elite rank (elite controllers)
    "cone-1": N * 6 * 10 + 2,
    "cone-2": N * 6 * 10 + 2,
    "cone-3": N * 6 * 10 + 2,
    "cone-4": N * 6 * 10,  # no elite controller evaluation
}


@pytest.fixture(scope="module")
def task():
    return SyntheticTeamEvaluator(n_predators=N, n_epochs=2, n_iterations=12)


@pytest.mark.parametrize("name", METHOD_NAMES)
def test_method_raises_best_fitness(name, task):
    """20 generations on a task needing complementary members beat generation 0 clearly."""
    result = train(make_method(name, seed=3, n_predators=N, population_size=P), task, 20)
    best = [r["best_fitness"] for r in result.history]
    assert np.mean(best[-3:]) > best[0] + 0.1, best
    assert np.mean([r["mean_fitness"] for r in result.history[-3:]]) > result.history[0]["mean_fitness"]
    # the run's best team is the candidate with the best validation score (every method the same way)
    assert result.best_fitness == max(r["validation_fitness"] for r in result.history)
    assert result.best_team.shape == (N, 144)
    assert task.coverage(result.best_team) > task.coverage(np.full((N, 144), 0.5))


@pytest.mark.parametrize("name", EXPECTED_EVALS)
def test_evaluations_per_generation(name):
    """Evaluations per generation are exactly what the procedure implies, in one call per phase."""
    ev = ScriptedEvaluator(N)
    method = make_method(name, seed=0, n_predators=N, population_size=P)
    for g in range(2):
        record, phases = run_generation(method, ev)
        assert record["evaluations"] == EXPECTED_EVALS[name]
        assert record["total_evaluations"] == (g + 1) * EXPECTED_EVALS[name]
        assert record["evals_per_second"] > 0
    two_phase = name in ("ccga", "cone", "cone-1", "cone-2", "cone-3")
    assert phases == (["genotypes", "elites"] if two_phase else ["genotypes"])
    assert sum(ev.calls) == 2 * EXPECTED_EVALS[name]
    assert len(ev.calls) == 2 * len(phases)  # one batch per phase


def test_ccga_elite_evaluation_flag_counts():
    ev = ScriptedEvaluator(N)
    record, phases = run_generation(
        make_method("ccga", n_predators=N, population_size=P, elite_evaluation=False), ev
    )
    assert record["evaluations"] == N * P and phases == ["genotypes"]
    every = make_method("ccga", n_predators=N, population_size=P, elite_evaluations=N * 15)
    assert run_generation(every, ev)[0]["evaluations"] == N * P + N * 15  # the whole elite of each population
    # at the paper's sizes CCGA and CONE spend the same evaluations per generation (Sect. 3.7)
    # (CONE's populations hold P // 6 * 6 neurons: 198 of 200 for three predators)
    for n in range(2, 7):
        ccga, cone = make_method("ccga", n_predators=n), make_method("cone", n_predators=n)
        assert ccga.params.elite_evaluations == cone.params.n_elite == (12, 8, 6, 5, 4)[n - 2]


def test_ccga_elite_evaluation_overwrites_the_selected_elite():
    """Team t re-evaluates the (t // n)-th elite of population (t + g) % n; only that genotype is credited."""
    m = make_method("ccga", n_predators=2, population_size=40, elite_evaluations=6)  # elite 10
    ev = ScriptedEvaluator(2, lambda t, s, c: np.random.default_rng(c).uniform(size=(len(t), 2)) + 100 * c)
    req = m.ask_batch()
    m.tell_batch(ev.evaluate(req.teams, req.seeds))
    before = m.state.fitness.copy()
    ranked = np.argsort(-before, axis=1, kind="stable")
    req = m.ask_batch()
    result = ev.evaluate(req.teams, req.seeds)
    m.tell_batch(result)
    changed = m.state.fitness != before
    assert changed.sum() == 6
    for t in range(6):
        pop, r = t % 2, t // 2
        np.testing.assert_array_equal(req.teams[t, pop], m.state.genomes[pop, ranked[pop, r]])
        assert m.state.fitness[pop, ranked[pop, r]] == result.fitness[t, pop]
    for t in range(6):  # every collaborator is an elite genotype of its population
        for p in range(2):
            assert any(np.array_equal(req.teams[t, p], m.state.genomes[p, e]) for e in ranked[p, :10])


def _tagged(teams, seeds, call):
    """fitness[t, p] = 1000 p + t: tells which team and predator a fitness came from."""
    return 1000.0 * np.arange(teams.shape[1])[None, :] + np.arange(len(teams))[:, None]


def test_per_predator_fitness_is_credited_to_the_genotype_that_played_it():
    """Genotype of population i gets fitness[:, i] of its team (so the idle penalty works everywhere)."""
    for name in ("ccga", "mesp", "cone"):
        method = make_method(name, n_predators=N, population_size=P)
        method.tell_batch(ScriptedEvaluator(N, _tagged).evaluate(method.ask_batch().teams, None))
        f = method.state.fitness
        if name == "ccga":
            expected = 1000 * np.arange(N)[:, None] + np.arange(N * P).reshape(N, P)
        else:
            expected = 1000 * np.arange(N)[:, None, None] + np.arange(N * 60).reshape(N, 6, 10)
        np.testing.assert_array_equal(f, expected)
    cne = make_method("cne", n_predators=N, population_size=P)
    cne.tell_batch(ScriptedEvaluator(N, _tagged).evaluate(cne.ask_batch().teams, None))
    np.testing.assert_array_equal(cne.state.fitness, 1000 * np.mean(np.arange(N)) + np.arange(P))


def test_evaluated_teams_follow_the_paper():
    """CNE copies one genotype; CCGA puts genotype r of population i at predator i; MESP at neuron j."""
    cne = make_method("cne", n_predators=N, population_size=P)
    teams = cne.ask_batch().teams
    assert teams.shape == (P, N, 144) and np.all(teams == cne.state.genomes[:, None, :])
    ccga = make_method("ccga", n_predators=N, population_size=P)
    teams = ccga.ask_batch().teams
    for i in range(N):
        np.testing.assert_array_equal(teams[i * P : (i + 1) * P, i], ccga.state.genomes[i])
    mesp = make_method("mesp", n_predators=N, population_size=P)
    teams = mesp.ask_batch().teams.reshape(N, 6, 10, N, 6, 24)
    g = mesp.state.genomes
    for i in range(N):
        for j in range(6):
            np.testing.assert_array_equal(teams[i, j, :, i, j], g[i, j])
            for p in range(N):  # every other neuron comes from the right sub-population
                for q in range(6):
                    rows = teams[i, j, :, p, q]
                    assert all(any(np.array_equal(r, x) for x in g[p, q]) for r in rows)


def test_same_seed_same_run_and_seeds_differ():
    task = SyntheticTeamEvaluator(n_predators=2)
    runs = [train(make_method("cone", seed=s, n_predators=2, population_size=48), task, 3) for s in (5, 5, 6)]
    assert [r["best_fitness"] for r in runs[0].history] == [r["best_fitness"] for r in runs[1].history]
    np.testing.assert_array_equal(runs[0].best_team, runs[1].best_team)
    assert [r["best_fitness"] for r in runs[0].history] != [r["best_fitness"] for r in runs[2].history]


def test_step_equals_ask_tell():
    task = SyntheticTeamEvaluator(n_predators=2)
    a = make_method("ccga", seed=2, n_predators=2, population_size=48)
    b = make_method("ccga", seed=2, n_predators=2, population_size=48)
    ra, rb = a.step(task.evaluate), run_generation(b, task)[0]
    assert ra["best_fitness"] == rb["best_fitness"] and ra["evaluations"] == rb["evaluations"]
    np.testing.assert_array_equal(a.state.genomes, b.state.genomes)


def test_evaluation_seeds_are_derived_per_generation_and_phase():
    s = evaluation_seeds(1, 0, 0, 1000)
    assert s.dtype == np.uint64 and len(np.unique(s)) == 1000
    np.testing.assert_array_equal(s[:10], evaluation_seeds(1, 0, 0, 10))  # independent of batch size
    assert not np.array_equal(s[:10], evaluation_seeds(1, 1, 0, 10))
    assert not np.array_equal(s[:10], evaluation_seeds(1, 0, 1, 10))
    assert not np.array_equal(s[:10], evaluation_seeds(2, 0, 0, 10))


@pytest.mark.parametrize("name", ["cne", "ccga", "cone"])
def test_shared_starts_give_every_evaluation_of_a_generation_one_seed(name):
    m = make_method(name, seed=4, n_predators=2, population_size=48, shared_starts=True)
    task, generations = SyntheticTeamEvaluator(n_predators=2), []
    for _ in range(2):
        seeds = []
        while (req := m.ask_batch()) is not None:
            seeds.append(req.seeds)
            m.tell_batch(task.evaluate(req.teams, req.seeds))
        m.advance()
        generations.append(np.unique(np.concatenate(seeds)))
    assert [len(g) for g in generations] == [1, 1] and generations[0][0] != generations[1][0]
    assert generations[0][0] == evaluation_seeds(4, 0, 0, 1)[0]
    default = make_method(name, seed=4, n_predators=2, population_size=48).ask_batch()
    assert len(np.unique(default.seeds)) == len(default.seeds)  # the paper's way: a seed per evaluation
    with pytest.raises(ValueError, match="shared_starts=1 is not allowed: it must be True or False"):
        make_method(name, seed=4, n_predators=2, population_size=48, shared_starts=1)


@pytest.mark.parametrize("name", sorted(ALGORITHMS))
def test_state_dict_resumes_exactly(name):
    task = SyntheticTeamEvaluator(n_predators=2)
    kw = {"n_predators": 2, "population_size": 48}
    a = make_method(name, seed=9, **kw)
    train(a, task, 3)
    saved = save_load(a.state_dict())
    rest_a = train(a, task, 3)
    b = make_method(name, seed=0, **kw)  # another seed: everything must come from the state
    b.load_state_dict(saved)
    rest_b = train(b, task, 3)
    drop = ("seconds", "eval_seconds", "evals_per_second")
    strip = [{k: v for k, v in r.items() if k not in drop} for r in rest_a.history]
    assert strip == [{k: v for k, v in r.items() if k not in drop} for r in rest_b.history]
    np.testing.assert_array_equal(a.state.genomes, b.state.genomes)
    np.testing.assert_array_equal(rest_a.best_team, rest_b.best_team)
    assert rest_b.history[0]["generation"] == 3


def test_state_dict_only_between_generations():
    m = make_method("mesp", n_predators=2, population_size=48)
    m.ask_batch()
    with pytest.raises(RuntimeError, match="between generations"):
        m.state_dict()


def test_history_fields(task):
    result = train(make_method("cone", seed=1, n_predators=N, population_size=P), task, 2)
    rec = result.history[-1]
    for key in (
        "best_fitness",
        "mean_fitness",
        "gst",
        "sst",
        "n_between_recombinations",
        "evaluations",
        "evals_per_second",
        "seconds",
    ):
        assert key in rec
    assert len(rec["pop_S"]) == len(rec["pop_label"]) == len(rec["pop_specialized"]) == N
    assert all(lab in task.labels for lab in rec["pop_label"])
    assert 0.0 <= rec["gst"] <= 1.0 and 0.0 <= rec["sst"] <= 1.0
    json.dumps(result.history)  # JSON-able
    cne = train(make_method("cne", n_predators=N, population_size=P), task, 1).history[0]
    assert len(cne["pop_S"]) == 1 and cne["gst"] is None


def test_default_population_sizes_follow_table_3_and_the_equal_budget():
    """CONE/CCGA: Table 3's 600 // n in whole sub-populations; MESP and CNE: what spends CONE's
    evaluations."""
    assert [default_population_size("cone", n) for n in range(2, 7)] == [300, 198, 150, 120, 96]
    assert [default_population_size("ccga", n) for n in range(2, 7)] == [300, 198, 150, 120, 96]
    assert [default_population_size("mesp", n) for n in range(2, 7)] == [306, 198, 150, 120, 96]
    assert default_population_size("cne", 3) == 602  # 3 x 198 genotypes + 8 elite teams
    assert [default_population_size(f"cone-{i}", 3) for i in range(1, 5)] == [198] * 4  # CONE-4: MESP's rule
    m = make_method("cone", n_predators=3)
    assert m.params.population_size == 198 and m.state.genomes.shape == (3, 6, 33, 24)  # paper: 200 -> 33
    assert m.params.n_elite == 8


def test_keep_elite_preserves_the_elite():
    """keep_elite=True (not the paper's default) carries the elite over unmutated."""
    m = make_method("ccga", n_predators=2, population_size=40, keep_elite=True, mutation_p=1.0)
    ev = ScriptedEvaluator(2)
    while (req := m.ask_batch()) is not None:
        m.tell_batch(ev.evaluate(req.teams, req.seeds))
    order = np.argsort(-m.state.fitness[0], kind="stable")[:10]
    elite = m.state.genomes[0, order].copy()
    m.advance()
    np.testing.assert_array_equal(m.state.genomes[0, :10], elite)
    assert m.state.genomes.shape == (2, 40, 144)
