"""RayEvaluationPool on a local Ray: an actor killed mid-batch costs one line and its teams are evaluated
again on the actors left (the same results); the last actor killed fails the batch in one line naming its
node."""

import threading
import time

import numpy as np
import pytest

from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator

ray = pytest.importorskip("ray")


def slow_factory(delay: float):
    """The synthetic evaluator, `delay` seconds per chunk (defined here: cloudpickle ships it by value)."""

    class Slow(SyntheticTeamEvaluator):
        def evaluate(self, teams, seeds):
            time.sleep(delay)
            return super().evaluate(teams, seeds)

    return lambda: Slow(n_predators=2, n_epochs=2, n_iterations=10)


def kill_later(pool, actor: int, after: float) -> threading.Thread:
    t = threading.Thread(target=lambda: (time.sleep(after), ray.kill(pool._actors[actor], no_restart=True)))
    t.start()
    return t


TEAMS = np.random.default_rng(0).uniform(-1, 1, (8, 2, 144))
SEEDS = np.arange(8, dtype=np.uint64)


def test_an_actor_killed_mid_batch_is_replaced_by_the_others(capsys):
    from cone_mj.evaluate.pools.ray import RayEvaluationPool

    expected = SyntheticTeamEvaluator(n_predators=2, n_epochs=2, n_iterations=10).evaluate(TEAMS, SEEDS)
    pool = RayEvaluationPool(slow_factory(1.5), n_workers=2, chunks_per_worker=1)
    try:
        capsys.readouterr()
        killer = kill_later(pool, 1, 0.5)
        got = pool.evaluate(TEAMS, SEEDS, context="generation 4 (genotypes)")
        killer.join()
        again = pool.evaluate(TEAMS, SEEDS)  # the next batch runs on the actor left
    finally:
        pool.close()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("cone-mj: warning: Ray actor 1 on node ")
    assert err[0].endswith(
        "was lost (its node or process died) while evaluating teams 4-7 of generation 4 (genotypes): they "
        "are "
        "evaluated again on the 1 actor left (the same results)"
    )
    for result in (got, again):
        assert np.array_equal(result.team_fitness, expected.team_fitness)
        assert np.array_equal(result.capture_fitness, expected.capture_fitness)


def test_the_last_actor_killed_fails_the_batch_naming_its_node():
    from cone_mj.evaluate.pools.ray import RayEvaluationPool

    pool = RayEvaluationPool(slow_factory(1.5), n_workers=1, chunks_per_worker=1)
    try:
        node = pool.nodes[0]
        killer = kill_later(pool, 0, 0.5)
        with pytest.raises(RuntimeError) as e:
            pool.evaluate(TEAMS, SEEDS, context="generation 2 (genotypes)")
        killer.join()
    finally:
        pool.close()
    assert "\n" not in str(e.value)
    assert str(e.value) == (
        f"Ray evaluation actor failed while evaluating teams 0-7 of generation 2 (genotypes): Ray "
        f"actor 0 on node {node} was lost (its node or process died) while evaluating teams 0-7 of "
        "generation 2 "
        "(genotypes), and no actor is left"
    )
    assert not ray.is_initialized()
