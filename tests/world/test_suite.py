"""dm_control-style conformance checks over every registered task (cf. suite_test.py)."""

import collections

import numpy as np
import pytest

import cone_mj
from cone_mj.control import HeuristicPredator
from cone_mj.env import as_observation
from cone_mj.tasks import ALL_TASKS

# a small arena and short epochs, so that every sensor is exercised in seconds
OPTS = dict(arena_side=0.85, iterations=150)
IDS = [f"{name}-{next(iter(kw.values()))}" for name, kw in ALL_TASKS]


def _episode(env, seed_policy=0):
    """Observations, rewards and discounts of one episode driven by heuristic predators."""
    n = env.action_spec().shape[0]
    policy = HeuristicPredator()
    ts = env.reset()
    policy.reset(np.array([env.task.noise_seed], np.uint64))
    steps, t = [ts], 0
    while not ts.last():
        ts = env.step(policy.act(as_observation(ts.observation, n), t)[0])
        steps.append(ts)
        t += 1
    return steps


def run_args(env):
    """(task name, selector kwargs) of an environment made by cone_mj.load."""
    name, selector = env.task.spec.name.split("/")
    key = "team_type" if name == "pursuit" else "task_id"
    return name, {key: int(selector.rsplit("_", 1)[1])}


@pytest.fixture(scope="module", params=ALL_TASKS, ids=IDS)
def run(request):
    name, kw = request.param
    env = cone_mj.load(name, seed=5, prey="braitenberg", **kw, **OPTS)
    return env, _episode(env)


def test_observations_match_their_specs(run):
    env, steps = run
    spec = env.observation_spec()
    for ts in steps:
        assert isinstance(ts.observation, collections.OrderedDict)
        assert set(ts.observation) == set(spec)
        for key, value in ts.observation.items():
            spec[key].validate(value)
            assert value.dtype == spec[key].dtype


def test_reward_and_discount_in_range(run):
    env, steps = run
    rs = env.reward_spec()
    for ts in steps[1:]:
        rs.validate(np.asarray(ts.reward, dtype=rs.dtype))
        assert 0.0 <= ts.discount <= 1.0


def test_no_observation_is_constant(run):
    """Every observation key changes at some point of an episode."""
    env, steps = run
    for key in env.observation_spec():
        values = np.array([ts.observation[key] for ts in steps])
        if key == "captured" and np.all(values == values[0]):
            # a prey may escape a whole short epoch: pool longer episodes until one is caught
            name, kw = run_args(env)
            longer = cone_mj.load(name, **kw, seed=5, prey="braitenberg", **dict(OPTS, iterations=400))
            for _ in range(10):
                values = np.concatenate([values, [ts.observation[key] for ts in _episode(longer)]])
                if not np.all(values == values[0]):
                    break
        assert not np.all(values == values[0]), f"{key} is constant"


@pytest.mark.parametrize("name,kw", ALL_TASKS, ids=IDS)
def test_same_seed_same_trajectory_different_seed_different_start(name, kw):
    opts = dict(OPTS, iterations=30)
    a = cone_mj.load(name, seed=1, prey="braitenberg", **kw, **opts)
    b = cone_mj.load(name, seed=1, prey="braitenberg", **kw, **opts)
    c = cone_mj.load(name, seed=2, prey="braitenberg", **kw, **opts)
    sa, sb, sc = _episode(a), _episode(b), _episode(c)
    assert len(sa) == len(sb)
    for x, y in zip(sa, sb, strict=True):
        for key in x.observation:
            assert np.array_equal(x.observation[key], y.observation[key])
        assert x.reward == y.reward
    assert not np.array_equal(sa[0].observation["state"], sc[0].observation["state"])
    # successive episodes of one environment start differently too
    assert not np.array_equal(_episode(a)[0].observation["state"], sa[0].observation["state"])


@pytest.mark.parametrize("name,kw", ALL_TASKS, ids=IDS)
def test_model_names_are_unique(name, kw):
    import mujoco

    env = cone_mj.load(name, seed=0, **kw, **OPTS)
    model = env.physics.model.ptr
    for obj, count in (
        (mujoco.mjtObj.mjOBJ_BODY, model.nbody),
        (mujoco.mjtObj.mjOBJ_GEOM, model.ngeom),
        (mujoco.mjtObj.mjOBJ_JOINT, model.njnt),
        (mujoco.mjtObj.mjOBJ_SITE, model.nsite),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu),
        (mujoco.mjtObj.mjOBJ_SENSOR, model.nsensor),
    ):
        names = [mujoco.mj_id2name(model, obj, i) for i in range(count)]
        named = [n for n in names if n]
        assert len(named) == len(set(named)), obj
    assert model.body(f"predator_{kw.get('team_type', 1) and 0}").id > 0


def test_episode_return_is_team_fitness():
    """An episode's return equals the evaluator's team fitness for that epoch."""
    from cone_mj.evaluate.evaluator import Evaluator
    from cone_mj.tasks import get_task

    env = cone_mj.load("pursuit", team_type=1, seed=4, prey="braitenberg", **OPTS)
    ret = sum(ts.reward for ts in _episode(env)[1:])
    ev = Evaluator(get_task("pursuit", team_type=1, **OPTS), n_epochs=1, prey="braitenberg")
    res = ev.rollout(HeuristicPredator(), [4], [0])
    assert ret == pytest.approx(res.fitness.mean())
