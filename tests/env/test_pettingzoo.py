"""The PettingZoo parallel face passes PettingZoo's own parallel_api_test."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
from pettingzoo.test import parallel_api_test  # noqa: E402

from cone_mj.env.pettingzoo import PursuitParallelEnv  # noqa: E402

OPTS = dict(arena_side=1.0, iterations=40, prey="braitenberg")


@pytest.mark.parametrize("task,kw", [("pursuit", {"team_type": 7}), ("validation", {"task_id": 2})])
def test_parallel_api_test_passes(task, kw):
    parallel_api_test(PursuitParallelEnv(task, seed=0, **kw, **OPTS), num_cycles=100)


def test_agents_are_the_predators_and_share_the_team_reward():
    env = PursuitParallelEnv("pursuit", team_type=2, seed=0, **OPTS)
    obs, _ = env.reset(seed=3)
    assert env.agents == ["predator_0", "predator_1", "predator_2"]
    assert obs["predator_1"]["ir"].shape == (8,) and env.state().shape == (4, 6)
    _, rewards, _, _, _ = env.step({a: np.ones(2) for a in env.agents})
    assert len(set(rewards.values())) == 1
    with pytest.raises(ValueError, match="actions for predator_2 are missing"):
        env.step({"predator_0": np.ones(2), "predator_1": np.ones(2)})
    with pytest.raises(ValueError, match=r"action of predator_1 of shape \(3,\) is not allowed: expected \(2,\)"):
        env.step({"predator_0": np.ones(2), "predator_1": np.ones(3), "predator_2": np.ones(2)})
