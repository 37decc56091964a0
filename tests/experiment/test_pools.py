"""The evaluation pools are one table (experiment/pool_choice.py): the eval group lists it, the planner checks
each pool's keys and the worker count from it, the runner builds from it."""

import pytest

from cone_mj.evaluate.pools.shared import MAX_WORKERS_PER_CORE, default_workers
from cone_mj.experiment import run
from cone_mj.experiment.cli import UsageError, validate
from cone_mj.experiment.groups import group_options
from cone_mj.experiment.pool_choice import POOLS


def test_the_eval_group_is_the_pool_table():
    assert group_options("eval") == tuple(POOLS) == ("local", "ray", "warp")


@pytest.mark.parametrize("pool", ["local", "ray"])
def test_the_worker_cap_is_checked_when_planning(pool):
    cap = MAX_WORKERS_PER_CORE * default_workers()
    with pytest.raises(UsageError, match=rf"^workers={cap + 1} is not allowed: at most {cap} "):
        validate([f"eval={pool}", f"workers={cap + 1}"])


def test_a_key_of_another_pool_is_refused():
    with pytest.raises(
        UsageError, match=r"^eval.device='cuda' is not allowed with eval=local: it is for eval=warp$"
    ):
        validate(["eval.device=cuda"])


def test_the_runner_builds_the_planned_pool():
    _, plan = validate(["workers=0", "protocol=smoke"])
    with run.make_pool(plan) as pool:
        assert type(pool).__name__ == "EvaluationPool" and pool.n_workers == 0


def test_a_pools_own_packages_are_recorded_in_versions_json(tmp_path):
    """eval=warp's numbers depend on mujoco-warp and warp-lang too: its runs record them (issue 21)."""
    import json

    from cone_mj.experiment.pool_choice import POOLS
    from cone_mj.rundir import write_versions

    assert POOLS["warp"].packages == ("mujoco-warp", "warp-lang") and POOLS["local"].packages == ()
    write_versions(tmp_path, POOLS["warp"].packages)
    recorded = json.loads((tmp_path / "versions.json").read_text())
    assert {"mujoco", "numpy", "mujoco-warp", "warp-lang"} <= set(recorded)
