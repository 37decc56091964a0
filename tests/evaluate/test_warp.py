"""eval=warp on Warp's CPU device agrees with C MuJoCo (SPEC §11), at small sizes: the benchmark is
benchmarks/warp_agreement.py (100 epochs, 64 teams).

Marker gpu: skipped unless CONE_MJ_WARP_TESTS=1 (tests/conftest.py). MuJoCo Warp compiles its kernels on first
use (minutes on a cold cache, WARP_CACHE_PATH), and its CPU device is slow (about 1 ms a world-iteration).
"""

import importlib.util

import numpy as np
import pytest

from cone_mj.world.config import PHYSICS

pytestmark = [
    pytest.mark.gpu,
    pytest.mark.skipif(importlib.util.find_spec("mujoco_warp") is None, reason="MuJoCo Warp not installed"),
]


@pytest.fixture
def physics_agree():
    """cone_mj.evaluate.warp_physics_agreement, imported when a test runs (importing Warp takes seconds; skips
    take none)."""
    from cone_mj.evaluate import warp_physics_agreement

    return warp_physics_agreement


@pytest.fixture
def evaluation_agree():
    """cone_mj.evaluate.warp_evaluation_agreement, imported when a test runs (as physics_agree)."""
    from cone_mj.evaluate import warp_evaluation_agreement

    return warp_evaluation_agreement


@pytest.mark.parametrize("physics", PHYSICS)
def test_fixed_commands_follow_c_mujoco_within_1e4_m(physics, physics_agree):
    r = physics_agree.trajectory_error(physics, n_worlds=4, iterations=50)
    assert r["max_error_m"] < 1e-4, r["error_m_by_iteration"]
    # open space: nothing touched, the same walls seen
    assert r["ir_decision_flips"] == 0 and r["touches"] == 0


@pytest.mark.parametrize("physics", PHYSICS)
def test_the_sensing_pass_decides_as_c_mujoco_at_the_same_states(physics, physics_agree):
    r = physics_agree.sensing_agreement(physics, n_worlds=4, iterations=40)
    # the chase sees walls and robots, and touches the prey
    assert r["ir_hits"] > 500 and r["contacts"] > 20, r
    assert r["ir_max_diff"] < 1e-4
    assert r["ir_decision_flips"] == 0 and r["contact_decision_flips"] == 0, r
    assert r["contact_distance_max_diff_m"] < 1e-6


@pytest.mark.parametrize("physics", PHYSICS)
def test_scripted_captures_are_decided_as_on_the_cpu(physics, physics_agree):
    r = physics_agree.scripted_captures(physics)
    assert r["touches"] > 0 and r["captures"] > 0, r
    assert r["touch_flips"] == 0 and r["capture_flips"] == 0, r


@pytest.mark.parametrize("physics", PHYSICS)
def test_heuristic_predators_capture_on_warp_as_on_the_cpu(physics, evaluation_agree):
    # 32 epochs of each of team types 2 and 7 resolve only gross errors: an epoch scores 0 or about 200
    # iterations immobilized and the engines' epochs diverge, so the pooled share of epochs with a capture has
    # a standard error of about 0.09 and the mean about 30 % (4 epochs, the size before the heuristic ran on
    # the device loop, failed on noise alone: 21 against 124). SPEC §11's 15 % is the benchmark's
    # (benchmarks/warp_agreement.py, 100 epochs or more).
    stats = [evaluation_agree.capture_statistics(t, physics, epochs=32, iterations=300) for t in (2, 7)]
    cpu, warp = sum(s["cpu_mean"] for s in stats), sum(s["warp_mean"] for s in stats)
    share = {k: np.mean([s[f"{k}_epochs_with_capture"] for s in stats]) for k in ("cpu", "warp")}
    seen = [(s["team_type"], s["cpu_mean"], s["warp_mean"]) for s in stats], share
    assert cpu > 0 and warp > 0, seen
    assert abs(share["warp"] - share["cpu"]) <= 0.2, seen
    assert 0.5 <= warp / cpu <= 2.0, seen


@pytest.mark.parametrize("physics", PHYSICS)
def test_random_teams_rank_as_on_the_cpu(physics, evaluation_agree):
    r = evaluation_agree.rank_agreement(physics, teams=12, n_epochs=1, iterations=100)
    assert r["spearman_fitness"] >= 0.9, r


@pytest.mark.parametrize("physics", PHYSICS)
def test_the_same_seed_on_the_same_device_gives_the_same_result(physics, evaluation_agree):
    r = evaluation_agree.repeatability(physics, teams=3, iterations=30)
    assert r["identical"], r["fitness"]


def test_the_warp_pool_evaluates_like_an_evaluation_pool():
    from cone_mj.evaluate.factory import EvaluatorFactory
    from cone_mj.evaluate.pools.warp import WarpEvaluationPool

    factory = EvaluatorFactory.make(
        "pursuit", team_type=2, n_epochs=2, iterations=20, arena_side=0.8, physics="planar"
    )
    teams = np.random.default_rng(0).uniform(-1, 1, size=(5, 3, 144))
    with WarpEvaluationPool(factory, device="cpu", nworld=4) as pool:
        res = pool.evaluate(teams, np.arange(5, dtype=np.uint64), context="generation 0")
        assert (pool.n_predators, pool.n_epochs, pool.nworld) == (3, 2, 4)
        assert pool.last_stats["evaluations"] == 5
    assert res.fitness.shape == (5, 3) and res.iterations == 5 * 2 * 20
    cpu = factory().evaluate(teams, np.arange(5, dtype=np.uint64))
    # chunks of 3, 3, 4 worlds
    assert np.array_equal(res.label_counts.sum(axis=-1), cpu.label_counts.sum(axis=-1))


def test_a_run_with_eval_warp(tmp_path, monkeypatch, capsys):
    from ..experiment.helpers import cli

    monkeypatch.chdir(tmp_path)
    code, out, err = cli(
        capsys,
        "protocol=smoke",
        "protocol.generations=1",
        "protocol.iterations=10",
        "eval=warp",
        "render=false",
        f"hydra.run.dir={tmp_path / 'run'}",
    )
    assert code == 0, err
    assert "eval=warp, device=cpu" in out
    assert (tmp_path / "run" / "summary.json").exists()
    # another engine: told in one line
    code, out, err = cli(capsys, f"resume={tmp_path / 'run'}", "eval=local")
    assert code == 0 and "ran on eval=warp, it continues on eval=local: another physics engine" in err
