"""A Gymnasium VectorEnv of N pursuit environments in one mujoco.batch: `cone_mj.make_vec(task, num_envs=N)`.

Environment i is the Gymnasium face (cone_mj.env.gym) with its own episode stream, stepped together with
the others by the evaluator's world code (cone_mj.env.batch): with seed s it gives the very trajectory a
PursuitGymEnv reset with seed s gives. Autoreset is gymnasium's default NEXT_STEP: the step after an
environment's episode ended resets it (its action is ignored, its reward 0) and returns the first
observation of its next episode. info["episode_index"] (mask "_episode_index") is the epoch each environment
reset into; "episode" is left to gymnasium's RecordEpisodeStatistics ({r, l, t}). After close() every call
raises gymnasium's ClosedEnvironmentError.
"""

from __future__ import annotations

import numbers

import numpy as np

from cone_mj.core import checks
from cone_mj.core.optional import needs
from cone_mj.core.seeds import fresh_seed
from cone_mj.env.actions import as_wheels
from cone_mj.env.batch import EpisodeBatch
from cone_mj.env.observation import observation_specs
from cone_mj.tasks.registry import get_task

with needs("cone_mj.make_vec (cone_mj.env.vector)"):
    from gymnasium import spaces
    from gymnasium.error import ClosedEnvironmentError, ResetNeeded
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space

    from cone_mj.env.gym import box

__all__ = ["PursuitVectorEnv"]

CALL = "envs.step(actions)"
INDEX = "episode_index"  # the info key of the epoch an environment reset into (SB3's adapter uses it too)


class PursuitVectorEnv(VectorEnv):
    """A gymnasium.vector.VectorEnv over N environments of cone_mj.load(task, **kwargs) in one BatchSim.

    reset(seed=s) restarts environment i at epoch 0 of seed s + i, reset(seed=[...]) each at its own, reset()
    goes on to each one's next epoch, as SyncVectorEnv over PursuitGymEnv does.

    Args:
        task: the registered task (pursuit, validation).
        num_envs: the number of environments N.
        seed: environment i's episode stream is seed + i; None: a random base.
        prey (str | None): the prey policy, as cone_mj.load's.
        nthread: mujoco.batch's threads.
        render_mode: None only (the vector env does not render).
        autoreset_mode (AutoresetMode): gymnasium's NEXT_STEP only.
        **overrides (Any): the task's settings: team_type or task_id and the world's.

    Raises:
        ValueError: a render_mode, another autoreset_mode, or a bad seed or task setting (one line).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        task: str = "pursuit",
        num_envs: int = 1,
        *,
        seed: int | None = None,
        prey=None,
        nthread: int = 1,
        render_mode: str | None = None,
        autoreset_mode=AutoresetMode.NEXT_STEP,
        **overrides,
    ):
        if render_mode is not None:
            raise ValueError(
                f"render_mode={render_mode!r} is not allowed: the vector env does not render "
                "(use PursuitGymEnv(..., render_mode='rgb_array') for frames)"
            )
        if AutoresetMode(autoreset_mode) != AutoresetMode.NEXT_STEP:
            raise ValueError(
                f"autoreset_mode={autoreset_mode!r} is not allowed: only gymnasium's default "
                f"{AutoresetMode.NEXT_STEP} is implemented"
            )
        self.task = get_task(task, **overrides)  # the family's selector and the task's options
        self.batch = EpisodeBatch(self.task, num_envs, prey=prey, nthread=nthread)
        self.num_envs = n = self.batch.n
        base = fresh_seed() if seed is None else checks.seed("seed", seed)
        self.batch.reseed(np.arange(n), [base + i for i in range(n)])
        self.single_action_space = spaces.Box(-1.0, 1.0, (self.task.n_predators, 2), np.float64)
        self.action_space = batch_space(self.single_action_space, n)
        self.single_observation_space = spaces.Dict(
            {k: box(s) for k, s in observation_specs(self.task).items()}
        )
        self.observation_space = batch_space(self.single_observation_space, n)
        self.metadata = {**self.metadata, "render_fps": round(1 / self.task.world.iteration_time)}
        self.render_mode = None
        self._autoreset = np.zeros(n, bool)  # ended last step: reset at this one
        self._started = False

    def _check_open(self, call: str) -> None:
        if self.closed:
            raise ClosedEnvironmentError(
                f"Cannot call envs.{call}() after envs.close(): make a new vector env"
            )

    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        """Reset the environments (all, or those of options["reset_mask"]) into their next episodes.

        Args:
            seed: an integer s (environment i at epoch 0 of seed s + i), N seeds (int, or None for the next
                epoch), or None: each environment's next epoch.
            options: {"reset_mask": a (N,) bool array with a True}: only those environments reset.

        Returns:
            (tuple[dict, dict]): the observations (leading axis N) and the info {"episode_index": each
                environment's epoch, "_episode_index": the mask of those reset}.

        Raises:
            ValueError: a seed that is not an integer or N seeds, or a bad reset_mask.
            ClosedEnvironmentError: a call after close().
        """
        self._check_open("reset")
        n = self.num_envs
        mask = np.ones(n, bool)
        if options and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"])
            if mask.shape != (n,) or mask.dtype != bool or not mask.any():
                raise ValueError(
                    f"reset(options={{'reset_mask': ...}}) of shape {mask.shape} and dtype {mask.dtype} "
                    f"is not allowed: expected a ({n},) bool array with a True"
                )
        if isinstance(seed, numbers.Integral) and not isinstance(seed, bool):
            super().reset(seed=int(seed))
            seed = [int(seed) + i for i in range(n)]
        if seed is not None:
            if isinstance(seed, (str, bytes)) or not hasattr(seed, "__len__") or len(seed) != n:
                got = (
                    f"[{len(seed)} seeds]"
                    if hasattr(seed, "__len__") and not isinstance(seed, str)
                    else repr(seed)
                )
                raise ValueError(
                    f"reset(seed={got}) is not allowed: expected an integer or {n} seeds (int or None), "
                    "one per environment"
                )
            given = np.array([s is not None for s in seed]) & mask
            self.batch.reseed(np.flatnonzero(given), [s for s, g in zip(seed, given, strict=True) if g])
        ids = np.flatnonzero(mask)
        self.batch.start(None if mask.all() else ids)
        self.batch.observe()
        self._autoreset[ids] = False
        self._started = True
        return self.batch.observation(), {INDEX: self.batch.episode.copy(), f"_{INDEX}": mask}

    def step(self, actions):
        """Step every environment one iteration; an environment whose episode ended resets instead.

        Args:
            actions (ArrayLike): (N, n_predators, 2) wheel commands in [-1, 1].

        Returns:
            (tuple[dict, np.ndarray, np.ndarray, np.ndarray, dict]): observations, rewards (N,),
                terminated (N,), truncated (N,) and the info of the environments that reset.

        Raises:
            ResetNeeded: a step before reset().
            ValueError: actions of another dtype or shape, or not finite (one line).
            ClosedEnvironmentError: a call after close().
        """
        self._check_open("step")
        if not self._started:
            raise ResetNeeded("Cannot call envs.step() before calling envs.reset()")
        cmd = as_wheels(
            actions,
            self.action_space.shape,
            call=CALL,
            name="actions",
            what=f"one ({self.task.n_predators}, 2) wheel command array per environment",
        )
        ending = self._autoreset
        n = self.num_envs
        rewards, terminated, truncated = np.zeros(n), np.zeros(n, bool), np.zeros(n, bool)
        if not ending.all():
            rewards, terminated, truncated = self.batch.advance(
                cmd, None if not ending.any() else np.flatnonzero(~ending)
            )
        infos = {}
        if ending.any():
            self.batch.start(np.flatnonzero(ending))
            infos = {INDEX: self.batch.episode.copy(), f"_{INDEX}": ending.copy()}
        self.batch.observe()
        self._autoreset = terminated | truncated
        return self.batch.observation(), rewards, terminated, truncated, infos

    def close_extras(self, **kwargs):
        """Release the batch (gymnasium's close() calls it); later calls raise ClosedEnvironmentError."""
        self.batch = None
