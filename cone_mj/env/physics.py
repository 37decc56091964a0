"""The MuJoCo physics of the dm_control face: plain mj_step, as mujoco.batch steps the fast evaluator's."""

from __future__ import annotations

import warnings

import mujoco

from cone_mj.core.gl import ensure_backend, is_gl_error, render_error
from cone_mj.world.sim import DataSim

# dm_control's import runs glfw.init(), which warns without a display; cone_mj's first render chooses the
# backend (core/gl.py), so that warning says nothing here. Only the warning is silenced, nothing is set.
with warnings.catch_warnings():
    warnings.filterwarnings("ignore", module="glfw")
    from dm_control.mujoco import engine


class Physics(engine.Physics):
    """MuJoCo physics stepped with plain mj_step, exactly as mujoco.batch steps it."""

    legacy_step = False

    def after_reset(self):
        """Complete the state after a reset (mj_forward), as dm_control's hook does."""
        mujoco.mj_forward(self.model.ptr, self.data.ptr)

    def sim(self) -> DataSim:
        """The world's view of this physics (the model and data the world code reads and steps).

        Returns:
            A DataSim over this physics' model and data.
        """
        return DataSim(self.model.ptr, self.data.ptr)

    def render(self, height: int = 240, width: int = 320, *args, **kwargs):
        """Render a frame with dm_control's render; the offscreen buffer grows to any size asked for.

        The first render of the process chooses and loads the OpenGL backend (cone_mj.core.gl).

        Args:
            height: the frame's height in pixels.
            width: the frame's width in pixels.
            *args (Any): dm_control's (camera_id, overlays, depth, ...).
            **kwargs (Any): dm_control's, by name.

        Returns:
            (np.ndarray): the (height, width, 3) uint8 frame (or dm_control's depth or segmentation).

        Raises:
            RuntimeError: no OpenGL backend could render (one line saying what to install or set).
        """
        ensure_backend()
        vis = self.model.vis.global_
        if width > vis.offwidth or height > vis.offheight:
            vis.offwidth, vis.offheight = max(width, vis.offwidth), max(height, vis.offheight)
            with self._contexts_lock:
                if self._contexts:
                    self._free_rendering_contexts()
        try:
            return super().render(height, width, *args, **kwargs)
        except Exception as e:
            if is_gl_error(e):
                raise render_error(e) from None
            raise
