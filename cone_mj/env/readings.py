"""Sensor readings kept equal to a physics' current qpos however it was set (the model's sensor stage is off).

The compiled model disables MuJoCo's sensor stage (the fast evaluator senses
once per iteration, not in every substep), so dm_control's `reset_context`
leaves sensordata zeroed and `physics.forward()` or `mj_forward` leave the
previous state's readings. `Readings.refresh` runs the evaluator's own
sensing pass (`DataSim.sense`) on a scratch MjData at the physics' qpos and
writes the readings into the physics' sensordata, touching nothing else
(contacts, accelerations and warm starts stay the physics').
"""

from __future__ import annotations

import mujoco
import numpy as np

from cone_mj.world.sim import DataSim


class Readings:
    """Refreshes a physics' sensordata from its qpos, skipping states whose readings are already current."""

    def __init__(self):
        self._scratch: tuple[mujoco.MjModel, mujoco.MjData] | None = None
        self._sensed: np.ndarray | None = None  # qpos and sensordata right after the last sensing pass

    def mark(self, data) -> None:
        """Record that data's sensordata was just sensed at its qpos (by the step's or the placement's own
        pass)."""
        self._sensed = np.concatenate([data.qpos, data.sensordata])

    def current(self, data) -> bool:
        """True when data's qpos and sensordata are still those of the last sensing pass."""
        return self._sensed is not None and np.array_equal(
            self._sensed, np.concatenate([data.qpos, data.sensordata])
        )

    def refresh(self, physics) -> None:
        """Sense physics' current qpos (a dm_control Physics) into its sensordata, unless already current."""
        data = physics.data
        if self.current(data):
            return
        model = physics.model.ptr
        if self._scratch is None or self._scratch[0] is not model:
            self._scratch = (model, mujoco.MjData(model))
        scratch = self._scratch[1]
        scratch.qpos[:] = data.qpos
        DataSim(model, scratch).sense()
        data.sensordata[:] = scratch.sensordata
        self.mark(data)
