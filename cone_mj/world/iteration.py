"""One control iteration, split so both faces run exactly the same code around the physics step.

The evaluator calls begin, sim.step(n_substeps), finish; the dm_control
environment calls begin in Task.before_step and finish in Task.after_step,
with dm_control stepping the physics in between. finish evaluates the sensors
once, at the state the controllers read next (the substeps run without them).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from cone_mj.world import capture, sensors


@dataclasses.dataclass
class IterationInfo:
    touching: np.ndarray  # (B, n_pred, n_prey) bool
    captured: np.ndarray  # (B, n_prey) bool
    moved: np.ndarray  # (B, R) distance travelled during the iteration (m)
    end_xy: np.ndarray  # (B, R, 2) positions after the iteration
    n_predators: int
    sensor_range: float

    @functools.cached_property
    def proximity(self) -> np.ndarray:
        """(B, n_pred) closeness to the nearest prey after the iteration, in [0, 1].

        Computed on first use: only the approach term of the fitness needs it.
        """
        n = self.n_predators
        return sensors.prey_proximity(self.end_xy[:, :n], self.end_xy[:, n:], self.sensor_range)


def begin(world, sim, predator_cmd: np.ndarray, prey_cmd: np.ndarray) -> np.ndarray:
    """Apply wheel commands; return the positions (B, R, 2) at the start of the iteration."""
    start = world.xy(sim)
    world.command(sim, np.concatenate([predator_cmd, prey_cmd], axis=1))
    return start


def finish(
    world, sim, start_xy: np.ndarray, rule: str, k: int, eps: float, ids: np.ndarray | None = None
) -> IterationInfo:
    """Sense once, then contacts, displacement and the capture decision after the physics step.

    ids: the simulations stepped this iteration (None: all); only they are sensed.
    """
    sim.sense(ids)
    end = world.xy(sim)
    step = end - start_xy
    moved = np.hypot(step[..., 0], step[..., 1])
    touching = world.touching(sim)
    n = world.cfg.n_predators
    caught = capture.captured(rule, k, touching, moved[:, n:], eps)
    return IterationInfo(
        touching=touching,
        captured=caught,
        moved=moved,
        end_xy=end,
        n_predators=n,
        sensor_range=world.cfg.sensor_range,
    )
