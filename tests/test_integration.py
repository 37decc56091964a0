"""Neuro-evolution in the real world: worker-count invariance and dying workers."""

import os
import signal
import time

import numpy as np
import pytest

from cone_mj.evaluate.factory import EvaluatorFactory
from cone_mj.evaluate.pools.local import EvaluationPool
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
    with pytest.raises(
        RuntimeError, match=r"worker \d died .*while evaluating teams \d+-\d+ of generation 0"
    ):
        with EvaluationPool(factory, n_workers=2, chunks_per_worker=2) as pool:
            train(method, pool, generations=3)
    assert time.perf_counter() - started < 60


class SlowFactory(EvaluatorFactory):
    """Builds the real evaluator, whose evaluate() reports the worker's pid and then takes a minute."""

    def __call__(self):
        evaluator = super().__call__()

        def evaluate(teams, seeds):
            with open(os.environ["CONE_MJ_TEST_PIDS"], "a") as f:
                f.write(f"{os.getpid()}\n")
            time.sleep(60)

        evaluator.evaluate = evaluate
        return evaluator


_PARENT = """
import numpy as np
from cone_mj.evaluate.factory import EvaluatorFactory
from cone_mj.evaluate.pools.local import EvaluationPool
from tests.test_integration import SlowFactory, TINY
base = EvaluatorFactory.make("validation", task_id=1, n_epochs=1, prey="braitenberg", **TINY)
pool = EvaluationPool(SlowFactory(**{f: getattr(base, f) for f in base.__dataclass_fields__}), n_workers=2)
pool.evaluate(np.zeros((4, 1, 144)), np.arange(4, dtype=np.uint64))
"""


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is dead
        return f.read().split(")")[-1].split()[0] != "Z"


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs Linux (PR_SET_PDEATHSIG)")
def test_workers_die_with_a_killed_run_even_mid_chunk(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    pids = tmp_path / "pids"
    env = {**os.environ, "CONE_MJ_TEST_PIDS": str(pids)}
    root = Path(__file__).resolve().parents[1]
    proc = subprocess.Popen([sys.executable, "-c", _PARENT], cwd=root, env=env)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (not pids.exists() or len(pids.read_text().split()) < 2):
        assert proc.poll() is None
        time.sleep(0.05)
    workers = [int(p) for p in pids.read_text().split()]
    assert len(workers) == 2 and all(_alive(p) for p in workers)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(p) for p in workers):
        time.sleep(0.05)
    assert not any(_alive(p) for p in workers), "workers outlived the run that started them"
