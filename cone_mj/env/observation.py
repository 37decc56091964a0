"""The environment's observation of the world and its specs, one code for the single and the vector faces.

`ir` and `light` are the predators' rings, `state` every robot's pose and velocity clipped to its bounded
spec, `captured` the last iteration's capture decision; arrays carry a leading batch axis (B, ...).
"""

from __future__ import annotations

import collections

import numpy as np
from dm_env import specs

from cone_mj.core.layout import N_IR, N_LIGHT
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world.config import ROBOT_RADIUS
from cone_mj.world.world import Observation

# the `state` observation is clipped to its spec: positions within the arena, speeds within this x the top
# speed
SPEED_BOUND = 10.0


def state_bound(spec: TaskSpec) -> np.ndarray:
    """The upper bound (6,) of a robot's `state` row (x, y, heading, vx, vy, yaw rate); the lower is its
    negative."""
    side, top = spec.world.arena_side / 2, SPEED_BOUND * spec.world.prey_speed
    return np.array([side, side, np.pi, top, top, top / ROBOT_RADIUS])


def observation_specs(spec: TaskSpec) -> collections.OrderedDict:
    """The bounded dm_env specs of one environment's observation."""
    n, r, m = spec.n_predators, spec.world.n_robots, spec.n_prey
    high = state_bound(spec)
    return collections.OrderedDict(
        ir=specs.BoundedArray((n, N_IR), np.float64, 0.0, 1.0, name="ir"),
        light=specs.BoundedArray((n, N_LIGHT), np.float64, 0.0, 1.0, name="light"),
        state=specs.BoundedArray(
            (r, 6), np.float64, np.tile(-high, (r, 1)), np.tile(high, (r, 1)), name="state"
        ),
        captured=specs.BoundedArray((m,), np.float64, 0.0, 1.0, name="captured"),
    )


def observation_arrays(o: Observation, captured: np.ndarray, high: np.ndarray) -> collections.OrderedDict:
    """The observation of a batch (B, ...) of world observations; captured (B, n_prey) as floats."""
    state = np.clip(np.concatenate([o.pose, o.velocity], axis=-1), -high, high)
    # a copy: the caller keeps it
    return collections.OrderedDict(
        ir=o.predator_ir.copy(),
        light=o.light.copy(),
        state=state,
        captured=np.array(captured, dtype=np.float64),
    )
