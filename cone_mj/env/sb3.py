"""Stable-Baselines3's VecEnv over the vector env (needs stable-baselines3, the `rl` extra).

SB3 has its own vector API: an environment whose episode ended is reset within the same step, its last
observation kept in info["terminal_observation"] and a time limit flagged in info["TimeLimit.truncated"].
The adapter does that reset at once (the next episode of the same stream, as NEXT_STEP's would be) and
sets info["is_success"] to a capture that ended the episode, which SB3 logs as rollout/success_rate.
"""

from __future__ import annotations

import numpy as np

from cone_mj.core.optional import needs

with needs("cone_mj.env.sb3"):
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv

    from cone_mj.env.vector import INDEX, PursuitVectorEnv


class SB3VecEnv(VecEnv):
    """stable_baselines3 VecEnv over a PursuitVectorEnv (cone_mj.make_vec)."""

    def __init__(self, envs: PursuitVectorEnv):
        self.envs = envs
        self.render_mode = None
        super().__init__(envs.num_envs, envs.single_observation_space, envs.single_action_space)
        self._actions = None

    def reset(self):
        seeds = None if all(s is None for s in self._seeds) else list(self._seeds)
        obs, info = self.envs.reset(seed=seeds)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = [{INDEX: int(e)} for e in info[INDEX]]
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.envs.action_space.shape)

    def step_wait(self):
        obs, rewards, terminated, truncated, _ = self.envs.step(self._actions)
        dones = terminated | truncated
        infos = [{} for _ in range(self.num_envs)]
        if dones.any():
            for i in np.flatnonzero(dones):
                infos[i] = {
                    "terminal_observation": {k: v[i].copy() for k, v in obs.items()},
                    "TimeLimit.truncated": bool(truncated[i]),
                    "is_success": bool(terminated[i]),
                }
            fresh, _ = self.envs.reset(options={"reset_mask": dones})
            for k in obs:
                obs[k][dones] = fresh[k][dones]
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.envs.close()

    def get_attr(self, attr_name: str, indices=None) -> list:
        return [
            getattr(self, attr_name) if attr_name == "render_mode" else getattr(self.envs, attr_name)
            for _ in self._get_indices(indices)
        ]

    def set_attr(self, attr_name: str, value, indices=None) -> None:
        setattr(self.envs, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list:
        return [
            getattr(self.envs, method_name)(*method_args, **method_kwargs) for _ in self._get_indices(indices)
        ]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]
