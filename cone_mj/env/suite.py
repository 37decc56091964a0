"""The dm_control face of the world: `cone_mj.load(task, ...) -> control.Environment`.

One episode = one epoch. The agent commands the predators' wheels; the prey
policy is part of the environment. Placement, sensors, capture and scoring
are the very functions the fast evaluator runs (env/task.py; its physics env/physics.py).
"""

from __future__ import annotations

import warnings

import numpy as np

from cone_mj.control.prey import make_prey
from cone_mj.core import checks
from cone_mj.core.layout import N_IR
from cone_mj.core.seeds import fresh_seed
from cone_mj.env.physics import Physics
from cone_mj.env.pursuit_task import PursuitTask
from cone_mj.tasks.registry import get_task
from cone_mj.world.world import Observation, World

# dm_control's import runs glfw.init(), which warns without a display; cone_mj's first render chooses the
# backend (core/gl.py), so that warning says nothing here. Only the warning is silenced, nothing is set.
with warnings.catch_warnings():
    warnings.filterwarnings("ignore", module="glfw")
    from dm_control.mujoco.wrapper import core as mj_core
    from dm_control.rl import control


class PursuitEnvironment(control.Environment):
    """A control.Environment whose reward_spec is the task's bounded one (dm_control's is unbounded)."""

    def reward_spec(self):
        """The task's reward spec (PursuitTask.reward_spec).

        Returns:
            (specs.BoundedArray): a float64 scalar within the task's lowest and highest reward.
        """
        return self.task.reward_spec()


def as_observation(obs: dict, n_predators: int) -> Observation:
    """Turn an environment observation into a world Observation (prey IR zeroed) for the batched controllers.

    So the batched controllers can drive the environment: a batch of one, or of N from the vector env's
    observation (leading axis N).

    Args:
        obs: the environment's observation (ir, light, state), of one environment or N.
        n_predators: the team's size.

    Returns:
        The Observation, with a leading batch axis.
    """
    batched = np.ndim(obs["state"]) == 3
    state = np.asarray(obs["state"]) if batched else np.asarray(obs["state"])[None]
    ir = np.zeros(state.shape[:2] + (N_IR,))
    ir[:, :n_predators] = obs["ir"]
    light = np.asarray(obs["light"]) if batched else np.asarray(obs["light"])[None]
    return Observation(
        ir=ir, light=light, pose=state[..., :3], velocity=state[..., 3:], n_predators=n_predators
    )


def load(task: str, *, seed: int | None = None, prey=None, **overrides) -> control.Environment:
    """Build a dm_control environment of a registered task.

    For example `load("pursuit", team_type=2, seed=0)` or `load("validation", task_id=3)`.

    Args:
        task: the registered task: "pursuit" or "validation" (or an entry point's family).
        seed: the evaluation seed of the episode stream (episode k is its epoch k); None: a random one.
        prey (str | None): "evolved" (None: the default, when shipped), "braitenberg", an .npz path or a
            policy.
        **overrides (Any): the task family's selector (team_type, task_id, an entry point family's own; its
            default when not given) and world and task settings (arena_side, iterations, idle_exclusion, ...).

    Returns:
        A PursuitEnvironment: one episode per epoch, time_limit infinite (the task ends it).

    Raises:
        ValueError: an unknown task or setting, a bad value or seed (one line).
    """
    spec = get_task(task, **overrides)
    seed = fresh_seed() if seed is None else checks.seed("seed", seed)
    world = World(spec.world)
    physics = Physics.from_model(mj_core.MjModel(world.model))
    env_task = PursuitTask(spec, world, make_prey(prey), seed)
    return PursuitEnvironment(
        physics, env_task, time_limit=float("inf"), n_sub_steps=spec.world.n_substeps, legacy_step=False
    )
