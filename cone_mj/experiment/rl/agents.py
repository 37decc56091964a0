"""The predators of N worlds as one Stable-Baselines3 VecEnv of N x n_predators agents (parameter sharing).

Agent i * n_predators + j is predator j of world i: it observes its own IR then light rings (the PettingZoo
face's Box, float32), commands its own two wheels and gets its world's reward (the team's, as every
PettingZoo agent does). The N worlds are one `cone_mj.make_vec` (one mujoco.batch: the evaluator's world,
sensor, prey and capture code). Training starts: world i's lifetime L (n_epochs episodes) is epochs
0..n_epochs-1 of the run seed's training seed `evaluation_seeds(seed, L, 0, N)[i]`, never a held-out one.
An ended episode is reset in the same step, as SB3 expects; its agents' info carries the last observation,
"TimeLimit.truncated" and "capture" (the episode's capture score, the paper's fitness); at a lifetime's end
agent i * n_predators's info has "lifetime": its fitness and capture fitness (the means over its epochs).
"""

from __future__ import annotations

import numpy as np

from cone_mj.core.optional import needs
from cone_mj.core.seeds import evaluation_seeds
from cone_mj.experiment.rl.scoring import agent_rows

with needs("cone_mj.experiment.ippo"):
    from gymnasium import spaces
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv

    from cone_mj.env.vector import PursuitVectorEnv


def make_worlds(factory, n: int) -> PursuitVectorEnv:
    """n environments of the evaluator factory's task and prey (experiment.plan's `factory`), as
    cone_mj.make_vec builds them."""
    return PursuitVectorEnv(
        factory.task, n, seed=0, prey=factory.prey, **dict(factory.selector), **dict(factory.overrides)
    )


class AgentsVecEnv(VecEnv):
    """SB3 VecEnv over the predators of `n_worlds` worlds of `factory`'s task; lifetimes of `n_epochs`.

    lifetime_seeds(L) -> the worlds' seeds (n_worlds,) in lifetime L; default the run seed's training seeds.
    """

    def __init__(self, factory, n_worlds: int, n_epochs: int, seed: int, lifetime_seeds=None):
        self.worlds = make_worlds(factory, n_worlds)
        self.n_worlds, self.n_predators = self.worlds.num_envs, self.worlds.task.n_predators
        self.n_epochs, self.run_seed = int(n_epochs), int(seed)
        self.lifetime_seeds = lifetime_seeds or self.training_lifetime
        self.lifetime = np.zeros(self.n_worlds, dtype=np.int64)  # each world's current training lifetime
        self.sums = np.zeros((self.n_worlds, 2))  # each world's lifetime so far: fitness, capture
        width = sum(self.worlds.single_observation_space[k].shape[-1] for k in ("ir", "light"))
        obs_space = spaces.Box(0.0, 1.0, (width,), np.float32)
        act_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.render_mode = None
        super().__init__(self.n_worlds * self.n_predators, obs_space, act_space)
        self._actions = None

    def training_lifetime(self, lifetime: int) -> np.ndarray:
        """The worlds' seeds (n_worlds,) in training lifetime `lifetime`: the run seed's training seeds."""
        return evaluation_seeds(self.run_seed, lifetime, 0, self.n_worlds)

    def training_seeds(self, ids: np.ndarray) -> list[int]:
        """The seed of worlds ids in their current lifetimes (`lifetime_seeds(L)[i]`)."""
        return [int(self.lifetime_seeds(int(self.lifetime[i]))[i]) for i in ids]

    def _rows(self, obs: dict) -> np.ndarray:
        return agent_rows(obs["ir"], obs["light"])

    def reset(self) -> np.ndarray:
        self.lifetime[:], self.sums[:] = 0, 0.0
        obs, _ = self.worlds.reset(seed=self.training_seeds(np.arange(self.n_worlds)))
        self._reset_seeds()
        self._reset_options()
        return self._rows(obs)

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.n_worlds, self.n_predators, 2)

    def step_wait(self):
        n = self.n_predators
        obs, rewards, terminated, truncated, _ = self.worlds.step(self._actions)
        ended = terminated | truncated
        rows = self._rows(obs)
        infos = [{} for _ in range(self.num_envs)]
        if ended.any():
            ids = np.flatnonzero(ended)
            scorer, episode = self.worlds.batch.scorer, self.worlds.batch.episode  # before the reset
            capture, fitness = scorer.capture[ids], scorer.per_predator[ids].mean(axis=1)
            self.sums[ids] += np.stack([fitness, capture], axis=1)
            over = ids[episode[ids] + 1 >= self.n_epochs]  # a lifetime done: the next training seed
            for i, c in zip(ids, capture, strict=True):
                for j in range(n):
                    infos[i * n + j] = {
                        "terminal_observation": rows[i * n + j].copy(),
                        "TimeLimit.truncated": bool(truncated[i]),
                        "capture": float(c),
                    }
            for i in over:
                fit, cap = self.sums[i] / self.n_epochs
                infos[i * n]["lifetime"] = {"fitness": float(fit), "capture_fitness": float(cap)}
            self.sums[over] = 0.0
            self.lifetime[over] += 1
            seeds = [None] * self.n_worlds
            for i, s in zip(over, self.training_seeds(over), strict=True):
                seeds[i] = s
            fresh, _ = self.worlds.reset(seed=seeds, options={"reset_mask": ended})
            rows = rows.reshape(self.n_worlds, n, -1)
            rows[ended] = self._rows(fresh).reshape(self.n_worlds, n, -1)[ended]
            rows = rows.reshape(self.num_envs, -1)
        dones = np.repeat(ended, n)
        return rows, np.repeat(rewards, n).astype(np.float32), dones, infos

    def close(self) -> None:
        self.worlds.close()

    def get_attr(self, attr_name: str, indices=None) -> list:
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value, indices=None) -> None:
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list:
        return [getattr(self, method_name)(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]
