"""The Gymnasium face passes gymnasium's own environment checker and matches the dm_control face."""

import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

from cone_mj.env.gym import PursuitGymEnv  # noqa: E402

OPTS = dict(arena_side=1.0, iterations=30, prey="braitenberg")


@pytest.mark.parametrize("task,kw", [("pursuit", {"team_type": 2}), ("validation", {"task_id": 1})])
def test_check_env_passes_without_warnings(task, kw):
    env = PursuitGymEnv(task, seed=0, **kw, **OPTS)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)


def test_reset_seed_is_the_evaluator_seed():
    """reset(seed=s) gives epoch 0 of seed s, the same start as a fresh dm_control env with seed s."""
    import cone_mj

    env = PursuitGymEnv("pursuit", team_type=2, seed=9, **OPTS)
    obs, _ = env.reset(seed=4)
    fresh = cone_mj.load("pursuit", team_type=2, seed=4, **OPTS).reset().observation
    assert np.array_equal(obs["state"], fresh["state"])
    nxt, info = env.reset()
    assert info["episode_index"] == 1 and not np.array_equal(nxt["state"], obs["state"])


def test_episode_ends_truncated_at_the_epoch_end():
    env = PursuitGymEnv("pursuit", team_type=2, seed=0, **OPTS)
    env.reset(seed=0)
    flags = [env.step(env.action_space.sample())[2:4] for _ in range(30)]
    assert flags[-1] == (False, True) and all(f == (False, False) for f in flags[:-1])


def test_render_rgb_array():
    env = PursuitGymEnv("pursuit", team_type=2, seed=0, render_mode="rgb_array", render_size=64, **OPTS)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (64, 64, 3) and frame.dtype == np.uint8


def test_shimmy_compatibility_wrapper_passes_check_env_too():
    """shimmy's reset(seed=) sets task._random: the task reseeds its episode stream from it."""
    shimmy = pytest.importorskip("shimmy")
    import cone_mj

    env = shimmy.DmControlCompatibilityV0(cone_mj.load("pursuit", team_type=2, seed=0, **OPTS))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
    with pytest.raises(ValueError, match="random=3 is not allowed"):
        env.unwrapped._env.task.random = 3
