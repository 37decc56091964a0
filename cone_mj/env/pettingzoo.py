"""A PettingZoo parallel face: each predator is an agent (needs `pettingzoo` and `gymnasium`).

Agent `predator_i` observes its own IR and light rings and commands its two
wheels; every agent gets the team's reward. `state()` is the dm_control
`state` observation (every robot's pose and velocity) for centralised critics.
Seeding and episodes are those of the Gymnasium face (cone_mj.env.gym).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from cone_mj.env.gym import box
from cone_mj.env.suite import load

AGENT_KEYS = ("ir", "light")  # the per-predator rows of the dm_control observation


class PursuitParallelEnv(ParallelEnv):
    """pettingzoo.ParallelEnv over cone_mj.load(task, **kwargs)."""

    metadata = {"render_modes": [], "name": "cone_mj_pursuit_v0"}

    def __init__(self, task: str = "pursuit", **kwargs):
        self.env = load(task, **kwargs)
        n = self.env.action_spec().shape[0]
        self.possible_agents = [f"predator_{i}" for i in range(n)]
        self.agents: list[str] = []
        obs_spec = self.env.observation_spec()
        self._obs_space = spaces.Dict({k: box(obs_spec[k].replace(shape=obs_spec[k].shape[1:],
                                                                   minimum=0.0, maximum=1.0))
                                       for k in AGENT_KEYS})  # fmt: skip
        self._act_space = spaces.Box(-1.0, 1.0, (2,), np.float64)
        self.state_space = box(obs_spec["state"])
        self._last = None

    def observation_space(self, agent):
        return self._obs_space

    def action_space(self, agent):
        return self._act_space

    def _split(self, observation) -> dict:
        self._last = observation
        return {a: {k: observation[k][i] for k in AGENT_KEYS} for i, a in enumerate(self.possible_agents)}

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self.env.task.reseed(seed)
        ts = self.env.reset()
        self.agents = list(self.possible_agents)
        return self._split(ts.observation), {a: {} for a in self.agents}

    def step(self, actions: dict):
        missing = sorted(set(self.agents) - set(actions))
        if missing:
            raise ValueError(f"actions for {', '.join(missing)} are missing: every live predator acts each step")
        for a in self.agents:
            if np.shape(actions[a]) != (2,):
                raise ValueError(f"action of {a} of shape {np.shape(actions[a])} is not allowed: expected (2,), "
                                 "its (left, right) wheel commands in [-1, 1]")
        ts = self.env.step(np.stack([np.asarray(actions[a], dtype=np.float64) for a in self.possible_agents]))
        last = ts.last()
        terminated = bool(last and ts.discount == 0.0)
        agents = self.agents
        obs = self._split(ts.observation)
        if last:
            self.agents = []
        return (obs, {a: float(ts.reward) for a in agents}, {a: terminated for a in agents},
                {a: bool(last and not terminated) for a in agents}, {a: {} for a in agents})

    def state(self) -> np.ndarray:
        return np.asarray(self._last["state"])
