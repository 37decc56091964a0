"""Stable-Baselines3 through the vector env: the adapter's same-step resets, and a few hundred PPO steps
(skipped without stable-baselines3, the `rl` extra)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import cone_mj  # noqa: E402
from cone_mj.control import HeuristicPredator  # noqa: E402
from cone_mj.env import as_observation  # noqa: E402
from cone_mj.env.sb3 import SB3VecEnv  # noqa: E402

KW = dict(task_id=1, arena_side=0.6, iterations=20, physics="planar")


def test_an_ended_episode_is_reset_in_the_same_step_as_sb3_expects():
    """Environment i is a PursuitGymEnv with seed 3 + i reset as soon as its episode ends: the step returns
    the next episode's first observation and keeps the last one in info["terminal_observation"]."""
    from cone_mj.env.gym import PursuitGymEnv

    n = 4
    sb3 = SB3VecEnv(cone_mj.make_vec("validation", n, seed=3, **KW))
    singles = [PursuitGymEnv("validation", **KW) for _ in range(n)]
    obs = sb3.reset()
    first = [env.reset(seed=3 + i)[0] for i, env in enumerate(singles)]
    assert all(np.array_equal(obs["state"][i], f["state"]) for i, f in enumerate(first))
    chase = HeuristicPredator()  # catches some prey within the 20 iterations
    chase.reset(np.arange(n, dtype=np.uint64))
    ends = captures = 0
    for t in range(60):
        a = chase.act(as_observation(obs, 1), t)
        obs, rewards, dones, infos = sb3.step(a)
        for i, env in enumerate(singles):
            last, reward, terminated, truncated, _ = env.step(a[i])
            assert rewards[i] == np.float32(reward) and dones[i] == (terminated or truncated)
            if dones[i]:
                assert np.array_equal(infos[i]["terminal_observation"]["state"], last["state"])
                assert infos[i]["TimeLimit.truncated"] == truncated and infos[i]["is_success"] == terminated
                last = env.reset()[0]
                ends, captures = ends + 1, captures + int(terminated)
            for key in last:
                assert np.array_equal(obs[key][i], last[key]), f"env {i} {key}"
    assert ends >= n and captures >= 1


def test_ppo_learns_a_few_hundred_steps_through_the_example(tmp_path):
    spec = importlib.util.spec_from_file_location(
        "ppo_validation1", Path(__file__).resolve().parents[2] / "examples" / "ppo_validation1.py"
    )
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    result = example.main(
        [
            "--steps",
            "256",
            "--envs",
            "4",
            "--n-steps",
            "32",
            "--batch-size",
            "64",
            "--n-epochs",
            "1",
            "--iterations",
            "20",
            "--arena-side",
            "0.6",
            "--eval-every",
            "128",
            "--eval-episodes",
            "4",
            "--out",
            str(tmp_path / "ppo.png"),
        ]
    )
    assert result["total_steps"] >= 256
    assert all(0.0 <= c <= 1.0 for c in result["curve"]["held_out"]) and (tmp_path / "ppo.png").is_file()
