"""The local pool: a worker count it cannot serve is refused; a silent (stopped) worker fails the batch."""

import functools
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from cone_mj.evaluate.pools import local, shared
from cone_mj.evaluate.pools.local import EvaluationPool
from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
from tests.experiment.helpers import ROOT

FACTORY = SyntheticTeamEvaluator.factory(n_predators=2, n_epochs=2, n_iterations=10)


class SlowEvaluator(SyntheticTeamEvaluator):
    """The synthetic evaluator, `delay` seconds slower per batch (a chunk longer than the silence timeout)."""

    def __init__(self, delay: float, **kwargs):
        super().__init__(**kwargs)
        self.delay = delay

    def evaluate(self, teams, seeds):
        time.sleep(self.delay)
        return super().evaluate(teams, seeds)


def test_more_workers_than_the_machine_serves_are_refused_before_any_starts():
    cap = shared.MAX_WORKERS_PER_CORE * shared.default_workers()
    started = time.monotonic()
    with pytest.raises(ValueError, match=rf"workers=1000 is not allowed: at most {cap} ") as e:
        EvaluationPool(FACTORY, n_workers=1000)
    assert "\n" not in str(e.value) and time.monotonic() - started < 1.0


def test_a_stopped_worker_fails_the_batch_within_the_silence_timeout():
    teams = np.random.default_rng(0).uniform(-1, 1, (20, 2, 144))
    with EvaluationPool(FACTORY, n_workers=2, silence_timeout=2.0) as pool:
        pool.evaluate(teams, np.arange(20))
        victim = pool._workers[1][0]
        os.kill(victim.pid, signal.SIGSTOP)
        started = time.monotonic()
        with pytest.raises(RuntimeError, match=r"evaluation worker 1 sent nothing for 2 s \(stopped or hung"):
            pool.evaluate(teams, np.arange(20), context="generation 1")
        assert time.monotonic() - started < 10
        victim.join(timeout=5)
        assert not victim.is_alive()


def test_a_stopped_pool_process_does_not_blame_its_workers():
    """Heartbeats that queued while this process was stopped (Ctrl-Z, then fg) show the workers were alive."""
    teams = np.random.default_rng(0).uniform(-1, 1, (4, 2, 144))
    slow = functools.partial(SlowEvaluator, 3.0, n_predators=2, n_epochs=2, n_iterations=10)
    with EvaluationPool(slow, n_workers=1, chunks_per_worker=1, silence_timeout=2.0) as pool:
        real_wait, slept = local.wait, []

        def stopped_wait(objects, timeout=None):  # this process sleeps through the whole chunk, once
            if not slept:
                slept.append(time.sleep(3.5))
                return real_wait(objects, 0)
            return real_wait(objects, timeout)

        local.wait = stopped_wait
        try:
            result = pool.evaluate(teams, np.arange(4))
        finally:
            local.wait = real_wait
    assert len(result.fitness) == 4


def test_a_slow_chunk_is_not_silence():
    """A worker busy for longer than the silence timeout keeps the batch alive with heartbeats."""
    slow = functools.partial(SlowEvaluator, 3.0, n_predators=2, n_epochs=2, n_iterations=10)
    with EvaluationPool(slow, n_workers=1, chunks_per_worker=1, silence_timeout=2.0) as pool:
        result = pool.evaluate(np.zeros((2, 2, 144)), np.arange(2))
    assert len(result.fitness) == 2


def test_a_local_ray_is_capped_like_the_local_pool():
    pytest.importorskip("ray")
    from cone_mj.evaluate.pools.ray import RayEvaluationPool

    with pytest.raises(ValueError, match=r"workers=1000 is not allowed: at most "):
        RayEvaluationPool(FACTORY, n_workers=1000)


UNGUARDED = {
    "pool": """
import numpy as np
from cone_mj.evaluate.pools.local import EvaluationPool
from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator

pool = EvaluationPool(SyntheticTeamEvaluator.factory(n_predators=2, n_epochs=2, n_iterations=10), n_workers=1)
pool.evaluate(np.zeros((2, 2, 144)), np.arange(2))
""",
    "problem": """
import numpy as np
import cone_mj

with cone_mj.Problem(protocol="smoke", seed=0, workers=1, run_dir="runs/mine", algorithm="mine") as p:
    p.evaluate(np.zeros((1, *p.team_shape)))
""",
}


@pytest.mark.parametrize("script", sorted(UNGUARDED))
def test_a_script_without_a_main_guard_is_told_the_guard_in_one_line(script, tmp_path):
    """Spawned workers import the main script: an unguarded one that starts a pool (or a Problem with a run
    directory) gets one line naming the guard from the worker and the pool, not multiprocessing's page of
    bootstrapping advice or a lock error from the parent's own run directory."""
    (tmp_path / "mine.py").write_text(UNGUARDED[script])
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run(
        [sys.executable, "mine.py"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 1
    lines = done.stderr.strip().splitlines()
    assert lines[0] == f"cone_mj: {local.UNGUARDED_MAIN}"  # the worker's one line
    assert lines[-1].endswith(f"evaluation worker 0 failed to build its evaluator: {local.UNGUARDED_MAIN}")
    assert "bootstrapping" not in done.stderr and "in use by another" not in done.stderr
