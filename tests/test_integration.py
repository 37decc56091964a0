"""Neuro-evolution in the real world: worker-count invariance and dying workers."""

import os
import signal
import time

import numpy as np
import pytest

from cone_mj.evaluate.factory import EvaluatorFactory
from cone_mj.evaluate.pool import EvaluationPool
from cone_mj.evo import make_method
from cone_mj.evo.trainer import train

TINY = dict(arena_side=1.0, iterations=40)


def _tiny_cone(workers):
    factory = EvaluatorFactory.make("validation", task_id=1, n_epochs=2, prey="braitenberg", **TINY)
    method = make_method("cone", seed=7, n_predators=1, population_size=24)
    with EvaluationPool(factory, n_workers=workers) as pool:
        return train(method, pool, generations=2)


def test_tiny_cone_run_is_identical_on_one_and_two_workers():
    one, two = _tiny_cone(1), _tiny_cone(2)
    assert np.array_equal(one.best_team, two.best_team)
    assert one.best_fitness == two.best_fitness
    for a, b in zip(one.history, two.history, strict=True):
        assert a["best_fitness"] == b["best_fitness"] and a["mean_fitness"] == b["mean_fitness"]
        assert a["evaluations"] == b["evaluations"] > 0


class DyingFactory(EvaluatorFactory):
    """Builds the real evaluator, which kills its own worker on its second batch."""

    def __call__(self):
        evaluator = super().__call__()
        real, calls = evaluator.evaluate, []

        def evaluate(teams, seeds):
            calls.append(1)
            if len(calls) == 2:
                os.kill(os.getpid(), signal.SIGKILL)
            return real(teams, seeds)

        evaluator.evaluate = evaluate
        return evaluator


def test_a_killed_worker_stops_the_run_with_a_clear_error():
    base = EvaluatorFactory.make("validation", task_id=1, n_epochs=1, prey="braitenberg", **TINY)
    factory = DyingFactory(**{f: getattr(base, f) for f in base.__dataclass_fields__})
    method = make_method("cone", seed=1, n_predators=1, population_size=24)
    started = time.perf_counter()
    with pytest.raises(RuntimeError, match=r"worker \d died .*while evaluating teams \d+-\d+ of generation 0"):
        with EvaluationPool(factory, n_workers=2, chunks_per_worker=2) as pool:
            train(method, pool, generations=3)
    assert time.perf_counter() - started < 60
