"""Batched views over MuJoCo state: many simulations (mujoco.batch) or one MjData.

Both expose (B, ...) arrays and step/forward/sense, so every world function is
written once and serves the fast evaluator and the dm_control environment.
"""

from __future__ import annotations

import mujoco
import numpy as np
from mujoco import batch as mj_batch

_NONE = mujoco.mjtStage.mjSTAGE_NONE.value
_POS = mujoco.mjtStage.mjSTAGE_POS.value
_D = mujoco.mjtDisableBit
# The substeps run without sensors (the model disables them); the one sensing
# pass per iteration runs the position stage with sensors on and no collision
# or constraints, which no sensor of the world needs.
SENSE_FLAGS = _D.mjDSBL_CONTACT.value | _D.mjDSBL_CONSTRAINT.value


class BatchSim:
    """nsim simulations of one model, stepped on `nthread` threads by mujoco.batch."""

    def __init__(self, model: mujoco.MjModel, nsim: int, nthread: int = 1):
        self.model = model
        self.nsim = nsim
        self._batch = mj_batch.Batch(model, nsim=nsim, nthread=nthread)
        self.qpos = self._batch.bind("qpos")
        self.qvel = self._batch.bind("qvel")
        self.ctrl = self._batch.bind("ctrl")
        self._sensordata = self._batch.bind("sensordata")
        self._flags = self._batch.expand("opt.disableflags")
        self._step_flags = model.opt.disableflags

    @property
    def sensordata(self) -> np.ndarray:
        return self._sensordata

    def reset(self, ids: np.ndarray | None = None) -> None:
        """Simulations ids (None: every one) back to the model defaults (state only, no forward)."""
        self._batch.reset(ids=ids, stage=_NONE)

    def forward(self) -> None:
        self._batch.forward()

    def step(self, nstep: int, ids: np.ndarray | None = None) -> None:
        self._batch.step(ids=ids, nstep=nstep)

    def sense(self, ids: np.ndarray | None = None) -> None:
        """Evaluate the sensors once at the current state (the one the controllers read)."""
        self._flags[:] = SENSE_FLAGS
        try:
            self._batch.forward(ids=ids, stage=_POS)
        finally:
            self._flags[:] = self._step_flags

    def data(self, sim: int) -> mujoco.MjData:
        """One simulation materialised as an MjData (for rendering)."""
        return self._batch.get_data(sim)


class DataSim:
    """One MjData seen as a batch of one; the arrays are live views."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        self.model, self._data = model, data
        self.nsim = 1

    @property
    def qpos(self) -> np.ndarray:
        return self._data.qpos[None]

    @property
    def qvel(self) -> np.ndarray:
        return self._data.qvel[None]

    @property
    def ctrl(self) -> np.ndarray:
        return self._data.ctrl[None]

    @property
    def sensordata(self) -> np.ndarray:
        return self._data.sensordata[None]

    def reset(self, ids: np.ndarray | None = None) -> None:
        mujoco.mj_resetData(self.model, self._data)

    def forward(self) -> None:
        mujoco.mj_forward(self.model, self._data)

    def step(self, nstep: int, ids: np.ndarray | None = None) -> None:
        if ids is None or len(ids):
            mujoco.mj_step(self.model, self._data, nstep)

    def sense(self, ids: np.ndarray | None = None) -> None:
        """Evaluate the sensors once at the current state, as BatchSim.sense does."""
        if ids is not None and not len(ids):
            return
        opt = self.model.opt
        flags, opt.disableflags = opt.disableflags, SENSE_FLAGS
        try:
            mujoco.mj_fwdPosition(self.model, self._data)
            mujoco.mj_sensorPos(self.model, self._data)
        finally:
            opt.disableflags = flags

    def data(self, sim: int = 0) -> mujoco.MjData:
        return self._data
