"""One core, two faces: the dm_control environment and the fast evaluator agree to the bit."""

import numpy as np
import pytest

import cone_mj
from cone_mj.control import HeuristicPredator, PredatorNet
from cone_mj.env import as_observation
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task
from cone_mj.world.config import PHYSICS

OPTS = dict(arena_side=1.0, iterations=120)


def _env_trajectory(env, controller, episodes):
    """qpos after every step, and the return, for each episode."""
    out = []
    n = env.action_spec().shape[0]
    for _ in range(episodes):
        ts = env.reset()
        controller.reset(np.array([env.task.noise_seed], np.uint64))
        qpos, ret, t = [], 0.0, 0
        while not ts.last():
            cmd = controller.act(as_observation(ts.observation, n), t)[0]
            ts = env.step(cmd)
            ret += ts.reward
            qpos.append(env.physics.data.qpos.copy())
            t += 1
        out.append((np.array(qpos), ret))
    return out


@pytest.mark.parametrize("physics", PHYSICS)
@pytest.mark.parametrize(
    "task,kw,policy",
    [
        ("pursuit", {"team_type": 2}, "heuristic"),
        ("pursuit", {"team_type": 7}, "net"),
        ("validation", {"task_id": 1}, "heuristic"),
    ],
)
def test_env_and_evaluator_give_identical_trajectories(task, kw, policy, physics):
    """Same controllers, same seed: the env's and the evaluator's qpos are bit-identical, every step."""
    seed, episodes = 11, 2
    kw = dict(kw, physics=physics)
    spec = get_task(task, **kw, **OPTS)
    n = spec.n_predators
    genome = np.random.default_rng(3).uniform(-3, 3, (1, n, 144))

    def make():
        return HeuristicPredator() if policy == "heuristic" else PredatorNet(genome)

    env = cone_mj.load(task, seed=seed, prey="braitenberg", **kw, **OPTS)
    env_runs = _env_trajectory(env, make(), episodes)
    ev = Evaluator(spec, n_epochs=episodes, prey="braitenberg")
    for epoch, (qpos_env, ret) in enumerate(env_runs):
        res = ev.rollout(make(), [seed], [epoch], trace=True)
        qpos_ev = res.trace["qpos"][:, 0]
        assert qpos_ev.shape == qpos_env.shape
        assert np.array_equal(qpos_ev, qpos_env), f"trajectories differ in epoch {epoch}"
        assert ret == pytest.approx(res.fitness[0].mean(), abs=1e-9)
