"""Offscreen OpenGL: the MUJOCO_GL choice cone_mj makes, and one line when rendering cannot start."""

from __future__ import annotations

import os
import sys

GL_HINT = ("set MUJOCO_GL=egl (software Mesa works on CPU-only machines) before mujoco or dm_control is "
           "imported, or import cone_mj first")


def choose_backend() -> str | None:
    """Default MUJOCO_GL to egl; return a warning when mujoco was imported first without a display."""
    if "MUJOCO_GL" in os.environ:
        return None
    late = [m for m in ("mujoco", "dm_control") if m in sys.modules]
    os.environ["MUJOCO_GL"] = "egl"
    headless = sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    if late and headless:
        return f"cone_mj: {late[0]} was imported before cone_mj with MUJOCO_GL unset, so rendering needs a display: {GL_HINT}"
    return None


def is_gl_error(error: BaseException) -> bool:
    """True for MuJoCo's and dm_control's 'no OpenGL context' failures."""
    text = str(error)
    return "OpenGL platform library has not been loaded" in text or "valid OpenGL context" in text or (
        type(error).__name__ == "GLFWError")


def render_error(error: BaseException) -> RuntimeError:
    """A one-line RuntimeError for a rendering failure that a MUJOCO_GL setting fixes."""
    return RuntimeError("rendering failed: mujoco found no OpenGL context (it picks its backend when imported; "
                        f"MUJOCO_GL unset means glfw, which needs a display): {GL_HINT}")
