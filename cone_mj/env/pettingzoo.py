"""A PettingZoo parallel face: each predator is an agent (needs `pettingzoo` and `gymnasium`).

Agent `predator_i` observes its own IR and light rings, by default as one Box (16,) (IR then light, the layout
SuperSuit's wrappers and most MARL libraries take; `env.layout` names the slices), or as the Dict {ir, light}
with observation="dict"; it commands its two wheels and every agent gets the team's reward. `state()` is the
dm_control `state` observation (every robot's pose and velocity) for centralised critics. Seeding and episodes
are those of the Gymnasium face (cone_mj.env.gym). `step` before `reset` or after every agent is done raises
ResetNeeded, an AssertionError as PettingZoo's own order checks raise.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from cone_mj.core.optional import needs

with needs("cone_mj.env.pettingzoo"):
    import gymnasium
    from gymnasium import spaces
    from pettingzoo import ParallelEnv

    from cone_mj.env.actions import as_wheels
    from cone_mj.env.gym import box
    from cone_mj.env.suite import load

__all__ = ["PursuitParallelEnv", "ResetNeeded"]

AGENT_KEYS = ("ir", "light")  # the per-predator rows of the dm_control observation
CALL = "env.step(actions)"
OBSERVATIONS = ("box", "dict")


class ResetNeeded(gymnasium.error.ResetNeeded, AssertionError):
    """A call that needs reset() first: gymnasium's ResetNeeded and the AssertionError of PettingZoo's."""


class PursuitParallelEnv(ParallelEnv):
    """A pettingzoo.ParallelEnv over cone_mj.load(task, **kwargs): each predator `predator_i` is an agent.

    Args:
        task: the registered task (pursuit, validation).
        observation: "box" (one (16,) array per agent, IR then light; `layout` names the slices) or "dict"
            ({ir, light}).
        render_mode: None only (the PettingZoo face does not render).
        **kwargs (Any): cone_mj.load's: seed, prey, team_type or task_id and the world's settings.

    Raises:
        ValueError: another observation or a render_mode (one line).
    """

    metadata = {"render_modes": [], "name": "cone_mj_pursuit_v0"}

    def __init__(
        self, task: str = "pursuit", *, observation: str = "box", render_mode: str | None = None, **kwargs
    ):
        if observation not in OBSERVATIONS:
            raise ValueError(
                f"observation={observation!r} is not allowed: use 'box' (one array per agent, IR then light) "
                "or 'dict' ({ir, light})"
            )
        if render_mode is not None:
            raise ValueError(
                f"render_mode={render_mode!r} is not allowed: the PettingZoo face does not render "
                "(use PursuitGymEnv(..., render_mode='rgb_array') for frames)"
            )
        self.env = load(task, **kwargs)
        self.render_mode, self._dict = None, observation == "dict"
        n = self.env.action_spec().shape[0]
        self.possible_agents = [f"predator_{i}" for i in range(n)]
        self.agents: list[str] = []
        obs_spec = self.env.observation_spec()
        rows = {
            k: box(obs_spec[k].replace(shape=obs_spec[k].shape[1:], minimum=0.0, maximum=1.0))
            for k in AGENT_KEYS
        }
        ends = np.cumsum([rows[k].shape[0] for k in AGENT_KEYS])
        self.layout = {
            k: slice(int(e - rows[k].shape[0]), int(e)) for k, e in zip(AGENT_KEYS, ends, strict=True)
        }
        self._obs_space = (
            spaces.Dict(rows) if self._dict else spaces.Box(0.0, 1.0, (int(ends[-1]),), np.float64)
        )
        self._act_space = spaces.Box(-1.0, 1.0, (2,), np.float64)
        self.state_space = box(obs_spec["state"])
        self._last = None

    def observation_space(self, agent):
        """The agent's observation space (every agent's is the same).

        Args:
            agent (str): the agent's name (predator_i).

        Returns:
            (gymnasium.spaces.Space): a Box (16,) in [0, 1], or the Dict {ir, light}.
        """
        return self._obs_space

    def action_space(self, agent):
        """The agent's action space: its (left, right) wheel commands, a Box (2,) in [-1, 1].

        Args:
            agent (str): the agent's name (predator_i).

        Returns:
            (gymnasium.spaces.Box): the space.
        """
        return self._act_space

    def _split(self, observation) -> dict:
        self._last = observation
        if self._dict:
            return {a: {k: observation[k][i] for k in AGENT_KEYS} for i, a in enumerate(self.possible_agents)}
        rows = np.concatenate([observation[k] for k in AGENT_KEYS], axis=1)
        return {a: rows[i] for i, a in enumerate(self.possible_agents)}

    def reset(self, seed: int | None = None, options: dict | None = None):
        """Start the next episode, every agent live: the next epoch, or with a seed epoch 0 of that seed.

        Args:
            seed: restart the episode stream at epoch 0 of this evaluation seed; None: the next epoch.
            options: not read (PettingZoo's signature).

        Returns:
            (tuple[dict, dict]): each agent's observation and each agent's (empty) info.
        """
        if seed is not None:
            self.env.task.reseed(seed)
        ts = self.env.reset()
        self.agents = list(self.possible_agents)
        return self._split(ts.observation), {a: {} for a in self.agents}

    def step(self, actions: dict):
        """Command every live agent's wheels for one iteration; the team's reward goes to each agent.

        Args:
            actions: each live agent to its (2,) wheel commands in [-1, 1].

        Returns:
            (tuple[dict, dict, dict, dict, dict]): observations, rewards, terminations, truncations and
                infos, each by agent; at the episode's end no agent is live.

        Raises:
            ResetNeeded: a step before reset() or after every agent is done.
            ValueError: actions that are not a dict of every live agent's wheel commands (one line).
        """
        if self._last is None:
            raise ResetNeeded("reset() needs to be called before step.")
        if not self.agents:
            raise ResetNeeded(
                "step() called after all agents are terminated or truncated: call reset() first"
            )
        cmd = self._wheels(actions)
        ts = self.env.step(cmd)
        last = ts.last()
        terminated = bool(last and ts.discount == 0.0)
        agents = self.agents
        obs = self._split(ts.observation)
        if last:
            self.agents = []
        return (
            obs,
            {a: float(ts.reward) for a in agents},
            {a: terminated for a in agents},
            {a: bool(last and not terminated) for a in agents},
            {a: {} for a in agents},
        )

    def _wheels(self, actions) -> np.ndarray:
        """The (n_predators, 2) wheel commands of a dict with one action per live agent; one line
        otherwise."""
        if not isinstance(actions, Mapping):
            raise ValueError(
                f"{CALL}: actions of type {type(actions).__name__} are not allowed: expected a dict "
                f"from each live agent ({self.agents[0]}, ...) to its (2,) wheel commands"
            )
        extra = [a for a in actions if a not in self.agents]
        if extra:
            raise ValueError(
                f"{CALL}: an action for {', '.join(map(str, extra))} is not allowed: "
                f"the live agents are {', '.join(self.agents)}"
            )
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(
                f"{CALL}: actions for {', '.join(missing)} are missing: every live predator acts each step"
            )
        return np.stack(
            [
                as_wheels(
                    actions[a],
                    (2,),
                    call=CALL,
                    name=f"action of {a}",
                    what="its (left, right) wheel commands in [-1, 1]",
                )
                for a in self.possible_agents
            ]
        )

    def state(self) -> np.ndarray:
        """Read the global state for centralised critics: the dm_control `state` observation.

        Returns:
            Every robot's pose and velocity, as the last reset() or step() observed them.

        Raises:
            ResetNeeded: a call before reset().
        """
        if self._last is None:
            raise ResetNeeded("reset() needs to be called before state.")
        return np.asarray(self._last["state"])
