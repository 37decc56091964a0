"""The dm_control contracts of the environment: observations of the physics passed in, bounded specs,
actions of the spec's shape, task options of the right type."""

import numpy as np
import pytest

import cone_mj

OPTS = dict(arena_side=1.0, iterations=20, prey="braitenberg")


def test_observation_is_a_function_of_the_physics():
    """Moving a robot through env.physics changes the observation read from that physics."""
    env = cone_mj.load("pursuit", team_type=2, seed=0, **OPTS)
    env.reset()
    env.step(np.zeros((3, 2)))
    before = env.task.get_observation(env.physics)
    prey_adr = env.task.world.layout.qpos_adr[-1]
    with env.physics.reset_context():  # put the prey right in front of predator 0
        pose = env.task.world.poses(env.physics.sim())[0]
        x, y, heading = pose[0]
        env.physics.data.qpos[prey_adr : prey_adr + 2] = [
            x + 0.08 * np.cos(heading),
            y + 0.08 * np.sin(heading),
        ]
    after = env.task.get_observation(env.physics)
    assert not np.array_equal(before["state"], after["state"])
    assert after["light"][0].max() > 0.5 > before["light"][0].max()
    assert after["ir"][0].max() > 0.5


def test_reward_and_state_specs_are_bounded():
    env = cone_mj.load("pursuit", team_type=2, seed=0, idle_exclusion=True, **OPTS)
    rs = env.reward_spec()
    assert (float(rs.minimum), float(rs.maximum)) == (-1.0, 1.0)
    state = env.observation_spec()["state"]
    assert np.all(np.isfinite(state.minimum)) and np.all(np.isfinite(state.maximum))
    ts = env.reset()
    while not ts.last():
        ts = env.step(np.ones((3, 2)))
        state.validate(ts.observation["state"])
        rs.validate(np.asarray(ts.reward))


def test_reseed_restarts_the_episode_stream():
    env = cone_mj.load("pursuit", team_type=2, seed=0, **OPTS)
    first = env.reset().observation["state"]
    env.reset()
    env.task.reseed(0)
    assert np.array_equal(env.reset().observation["state"], first)
    env.task.reseed(1)
    assert not np.array_equal(env.reset().observation["state"], first)


@pytest.mark.parametrize(
    "action,expect",
    [
        (np.zeros((2, 3)), r"action of shape \(2, 3\) is not allowed: expected \(3, 2\)"),
        (np.zeros(6), r"action of shape \(6,\) is not allowed: expected \(3, 2\)"),
        (np.zeros((4, 2)), r"action of shape \(4, 2\) is not allowed: expected \(3, 2\)"),
        (np.full((3, 2), np.nan), r"must be finite"),
        ("left", r"action 'left' is not allowed"),
    ],
)
def test_action_of_another_shape_is_refused(action, expect):
    env = cone_mj.load("pursuit", team_type=2, seed=0, **OPTS)
    env.reset()
    with pytest.raises(ValueError, match=expect) as e:
        env.step(action)
    assert "\n" not in str(e.value)


def test_action_out_of_range_is_clipped():
    """As MuJoCo clamps a limited actuator: 5.0 drives like 1.0."""
    a, b = (cone_mj.load("pursuit", team_type=2, seed=0, **OPTS) for _ in range(2))
    a.reset(), b.reset()
    for _ in range(5):
        ta, tb = a.step(np.full((3, 2), 5.0)), b.step(np.ones((3, 2)))
    assert np.array_equal(ta.observation["state"], tb.observation["state"])


@pytest.mark.parametrize(
    "kwargs,expect",
    [
        (dict(idle_exclusion="false"), r"idle_exclusion='false' is not allowed: it must be True or False"),
        (dict(team_type=2.0), r"team_type=2.0 is not allowed"),
        (dict(team_type=True), r"team_type=True is not allowed"),
        (dict(arena_side=1e9), r"arena_side=1000000000.0 is not allowed: it must be at most 100 m"),
    ],
)
def test_task_options_of_the_wrong_type_or_range_are_refused(kwargs, expect):
    kwargs = {"team_type": 2, **kwargs}
    with pytest.raises(ValueError, match=expect) as e:
        cone_mj.load("pursuit", seed=0, **kwargs)
    assert "\n" not in str(e.value)


def test_validation_task_id_must_be_an_integer():
    with pytest.raises(ValueError, match=r"task_id=1.0 is not allowed"):
        cone_mj.load("validation", task_id=1.0)
