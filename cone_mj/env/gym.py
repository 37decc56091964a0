"""A Gymnasium face of the dm_control environment: `cone_mj.env.gym.PursuitGymEnv` (needs `gymnasium`).

One episode is one epoch, as in dm_control; `reset(seed=s)` restarts the
episode stream so that the episode is epoch 0 of evaluation seed s (the fast
evaluator's), and `reset()` goes on to the next epoch. `terminated` is a
capture that ends the epoch (validation tasks 1-2), `truncated` the epoch's end;
`step` before `reset` or after either raises gymnasium's ResetNeeded. The reset info's "episode_index" is
the epoch; "episode" is left to gymnasium's RecordEpisodeStatistics.
"""

from __future__ import annotations

import numpy as np
from dm_env import specs

from cone_mj.core.optional import needs
from cone_mj.env.suite import load

with needs("cone_mj.env.gym"):
    import gymnasium
    from gymnasium import spaces
    from gymnasium.error import ResetNeeded

__all__ = ["PursuitGymEnv"]


def box(spec: specs.BoundedArray) -> spaces.Box:
    """A gymnasium Box of a bounded dm_env spec."""
    low = np.broadcast_to(spec.minimum, spec.shape).astype(spec.dtype)
    high = np.broadcast_to(spec.maximum, spec.shape).astype(spec.dtype)
    return spaces.Box(low=low, high=high, shape=spec.shape, dtype=spec.dtype)


class PursuitGymEnv(gymnasium.Env):
    """A gymnasium.Env over cone_mj.load(task, **kwargs); its observation is a Dict of the dm_control keys.

    Args:
        task: the registered task (pursuit, validation).
        render_mode: None, or "rgb_array" for `render()` frames.
        render_size: the frames' width and height in pixels.
        camera: the camera `render()` films from (the model's "top").
        **kwargs (Any): cone_mj.load's: seed, prey, team_type or task_id and the world's settings.

    Raises:
        ValueError: another render_mode (and cone_mj.load's refusals of a bad task setting).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        task: str = "pursuit",
        *,
        render_mode: str | None = None,
        render_size: int = 480,
        camera: str = "top",
        **kwargs,
    ):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode={render_mode!r} is not allowed: use None or 'rgb_array'")
        self.env = load(task, **kwargs)
        self.render_mode, self._render_size, self._camera = render_mode, int(render_size), camera
        self.action_space = box(self.env.action_spec())
        self.observation_space = spaces.Dict({k: box(s) for k, s in self.env.observation_spec().items()})
        self.metadata = {**self.metadata, "render_fps": round(1 / self.env.task.spec.world.iteration_time)}
        self._ended = "before"  # why step() needs a reset first, or None while an episode runs

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start the next episode: the next epoch, or with a seed epoch 0 of that evaluation seed.

        Args:
            seed: restart the episode stream at epoch 0 of this evaluation seed; None: the next epoch.
            options: not read (gymnasium's signature).

        Returns:
            (tuple[dict, dict]): the first observation and the info {"episode_index": the epoch}.
        """
        super().reset(seed=seed)
        if seed is not None:
            self.env.task.reseed(seed)
        ts = self.env.reset()
        self._ended = None
        return dict(ts.observation), {"episode_index": self.env.task.episode}

    def step(self, action):
        """Command the predators' wheels for one iteration.

        Args:
            action (ArrayLike): (n_predators, 2) wheel commands in [-1, 1] (clipped beyond).

        Returns:
            (tuple[dict, float, bool, bool, dict]): observation, reward, terminated (a capture that ends the
                epoch), truncated (the epoch's end) and an empty info.

        Raises:
            ResetNeeded: a step before reset() or after the episode ended.
            ValueError: an action of another dtype or shape, or not finite (one line).
        """
        if self._ended == "before":
            raise ResetNeeded("Cannot call env.step() before calling env.reset()")
        if self._ended:
            raise ResetNeeded(
                f"Cannot call env.step() after the episode ended ({self._ended}): call env.reset() first"
            )
        ts = self.env.step(action)
        last = ts.last()
        terminated = bool(last and ts.discount == 0.0)
        truncated = bool(last and not terminated)
        if last:
            self._ended = "terminated" if terminated else "truncated"
        return dict(ts.observation), float(ts.reward), terminated, truncated, {}

    def render(self):
        """Film the current state from the camera (render_mode "rgb_array").

        Returns:
            (np.ndarray | None): the (render_size, render_size, 3) uint8 frame, or None without render_mode.
        """
        if self.render_mode == "rgb_array":
            return self.env.physics.render(self._render_size, self._render_size, camera_id=self._camera)
        return None


# gymnasium.make("cone_mj/Pursuit-v0", team_type=2) and gymnasium.make_vec(..., num_envs=N) (the vector entry
# point, one mujoco.batch): registered on `import gymnasium` by the installed cone_mj_registration
# (cone_mj/env/site/, the same ids), and here for a checkout used without pip install
ENV_IDS = {"cone_mj/Pursuit-v0": "pursuit", "cone_mj/Validation-v0": "validation"}


def register() -> None:
    """Register the tasks with gymnasium (once)."""
    for env_id, task in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                env_id,
                entry_point="cone_mj.env.gym:PursuitGymEnv",
                vector_entry_point="cone_mj.env.vector:PursuitVectorEnv",
                kwargs={"task": task},
            )


register()
