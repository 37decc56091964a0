"""Evaluation pool: identical results on 0, 1 and 2 workers; a dead or failing worker
stops the batch with a RuntimeError naming the teams, within seconds; BLAS pinned."""

import os
import time

import numpy as np
import pytest

from cone_mj.core.seeds import evaluation_seeds
from cone_mj.evaluate.pools.local import EvaluationPool
from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
from cone_mj.evo import make_method, train
from tests.evo.helpers import BrokenFactory, EnvProbe

FACTORY = SyntheticTeamEvaluator.factory(n_predators=2, n_epochs=2, n_iterations=10)


@pytest.fixture(scope="module")
def batch():
    rng = np.random.default_rng(0)
    return rng.uniform(-2, 2, (101, 2, 144)), evaluation_seeds(4, 0, 0, 101)


def _same(a, b):
    for field in ("fitness", "team_fitness", "epoch_fitness", "switches", "possible", "label_counts"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    assert a.labels == b.labels and a.iterations == b.iterations


def test_one_and_two_workers_are_bit_identical(batch):
    teams, seeds = batch
    direct = FACTORY().evaluate(teams, seeds)
    with (
        EvaluationPool(FACTORY, n_workers=1) as one,
        EvaluationPool(FACTORY, n_workers=2, chunks_per_worker=3) as two,
    ):
        assert (one.n_predators, one.n_epochs) == (2, 2)
        _same(one.evaluate(teams, seeds), direct)
        _same(two.evaluate(teams, seeds), direct)
        assert two.last_stats["evaluations"] == 101 and two.last_stats["evals_per_second"] > 0
        # a whole run gives the same history on 1 and 2 workers
        runs = [
            train(make_method("cone", seed=1, n_predators=2, population_size=48), p, 3) for p in (one, two)
        ]
    assert [r["best_fitness"] for r in runs[0].history] == [r["best_fitness"] for r in runs[1].history]
    np.testing.assert_array_equal(runs[0].best_team, runs[1].best_team)
    local = train(make_method("cone", seed=1, n_predators=2, population_size=48), FACTORY(), 3)
    assert [r["best_fitness"] for r in local.history] == [r["best_fitness"] for r in runs[0].history]


def test_in_process_pool(batch):
    teams, seeds = batch
    with EvaluationPool(FACTORY, n_workers=0) as pool:
        _same(pool.evaluate(teams, seeds), FACTORY().evaluate(teams, seeds))


def test_killed_worker_raises_naming_the_teams(batch):
    teams, seeds = batch
    factory = SyntheticTeamEvaluator.factory(n_predators=2, kill_seed=int(seeds[60]))
    pool = EvaluationPool(factory, n_workers=2)
    started = time.monotonic()
    with pytest.raises(
        RuntimeError, match=r"died \(exit code -9\) while evaluating teams 50-74 of generation 3"
    ):
        pool.evaluate(teams, seeds, context="generation 3 (genotypes)")
    assert time.monotonic() - started < 10
    with pytest.raises(RuntimeError, match="closed"):
        pool.evaluate(teams, seeds)


def test_killed_worker_stops_a_training_run():
    """Through the trainer the error names the generation and phase."""
    n_teams = 2 * 6 * 8  # CONE genotype evaluations for 2 predators, sub-populations of 8
    kill = int(evaluation_seeds(7, 1, 0, n_teams)[5])
    factory = SyntheticTeamEvaluator.factory(n_predators=2, kill_seed=kill)
    with EvaluationPool(factory, n_workers=2) as pool:
        started = time.monotonic()
        with pytest.raises(RuntimeError, match=r"teams 0-\d+ of generation 1 \(genotypes\)"):
            train(make_method("cone", seed=7, n_predators=2, population_size=48), pool, 3)
        assert time.monotonic() - started < 10


def test_worker_exception_is_reported(batch):
    teams, seeds = batch
    factory = SyntheticTeamEvaluator.factory(n_predators=2, fail_seed=int(seeds[3]))
    with EvaluationPool(factory, n_workers=2) as pool:
        with pytest.raises(
            RuntimeError, match="raised while evaluating teams 0-24 of the batch: RuntimeError: synthetic"
        ):
            pool.evaluate(teams, seeds)


def test_broken_factory_fails_at_start():
    with pytest.raises(
        RuntimeError, match="worker 0 failed to build its evaluator: OSError: no such model file"
    ):
        EvaluationPool(BrokenFactory(), n_workers=1)


def test_workers_run_single_threaded_blas():
    before = {k: os.environ.get(k) for k in EnvProbe.names}
    with EvaluationPool(EnvProbe, n_workers=2) as pool:
        result = pool.evaluate(np.zeros((4, 1, 144)), np.arange(4, dtype=np.uint64))
    assert np.all(result.fitness == 1.0)
    assert {k: os.environ.get(k) for k in EnvProbe.names} == before  # the parent is left alone


def test_bad_worker_count():
    with pytest.raises(ValueError, match="n_workers=-1"):
        EvaluationPool(FACTORY, n_workers=-1)
