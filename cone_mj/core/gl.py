"""Offscreen OpenGL chosen at the first render (EGL by default), and one line when rendering cannot start.

MuJoCo and dm_control load their OpenGL backend's libraries when imported (none that map GL with
MUJOCO_GL unset: glfw's loads it only for a context); cone_mj patches neither. Every cone_mj render
calls `ensure_backend`, which picks the backend and only then loads it, re-importing their two backend
modules, so loading and stepping maps no GL library (a Mesa EGL makes a later `import triton` crash).
"""

from __future__ import annotations

import ctypes.util
import importlib
import os
import sys
import threading

from cone_mj.core.checks import one_line

GL_HINT = (
    "set MUJOCO_GL=egl (software Mesa works on CPU-only machines) or MUJOCO_GL=osmesa, with its library "
    "installed, before the first render"
)
DISABLED = ("disable", "disabled", "off", "false", "0")  # MUJOCO_GL values that turn rendering off
# the modules that read MUJOCO_GL when imported and load that backend's libraries then
BACKEND_MODULES = ("mujoco.rendering.classic.gl_context", "dm_control._render")
# the library each Linux backend needs (found as PyOpenGL finds it)
LIBRARIES = {
    "egl": "EGL",
    "osmesa": "OSMesa",
}

# the backend the first render chose ("" for MuJoCo's own default; None before), and whether it is loaded
_state: dict = {"chosen": None, "loaded": False}
_lock = threading.Lock()  # two first renders on two threads choose once


def chosen() -> str | None:
    """The backend the first render chose ("" for MuJoCo's own default), None before any render."""
    return _state["chosen"]


def default_backend() -> str | None:
    """EGL where its library is installed, else OSMesa where installed, else None (MuJoCo's default:
    glfw/cgl)."""
    if not sys.platform.startswith("linux"):
        return None
    return next((name for name, lib in LIBRARIES.items() if ctypes.util.find_library(lib)), None)


def check_backend(name: str) -> None:
    """Refuse, in one line, a backend that turns rendering off or whose library is not installed."""
    if name.lower() in DISABLED:
        raise RuntimeError(f"rendering failed: MUJOCO_GL={name} turns rendering off: {GL_HINT}")
    lib = LIBRARIES.get(name.lower())
    if lib and sys.platform.startswith("linux") and not ctypes.util.find_library(lib):
        raise RuntimeError(
            f"rendering failed: MUJOCO_GL={name} needs lib{lib}, which is not installed: {GL_HINT}"
        )


def ensure_backend() -> str:
    """Choose the backend once (the user's MUJOCO_GL, else default_backend()) and load it into mujoco and
    dm_control."""
    if not _state["loaded"]:
        with _lock:
            if not _state["loaded"]:
                _load(os.environ.get("MUJOCO_GL", "").strip() or default_backend() or "")
    return _state["chosen"]


def _load(name: str) -> None:
    """Set MUJOCO_GL to `name` and re-import the backend modules already imported, so they load it."""
    check_backend(name)
    if name:
        os.environ["MUJOCO_GL"] = name  # what the backend modules read; spawned processes inherit the choice
    _state["chosen"] = name
    try:
        for module in BACKEND_MODULES:
            if module in sys.modules:  # re-run their own choice, now with MUJOCO_GL set
                importlib.reload(sys.modules[module])
    except Exception as e:
        _state["chosen"] = None
        reason = one_line(e)
        raise RuntimeError(
            f"rendering failed: MUJOCO_GL={name!r} could not be loaded ({reason}): {GL_HINT}"
        ) from None
    mujoco = sys.modules.get("mujoco")
    gl_context = sys.modules.get(BACKEND_MODULES[0])
    if mujoco is not None and gl_context is not None and hasattr(gl_context, "GLContext"):
        mujoco.GLContext = gl_context.GLContext  # `from gl_context import *` copied the one of import time
    _state["loaded"] = True


def is_gl_error(error: BaseException) -> bool:
    """True for MuJoCo's and dm_control's 'no OpenGL context' failures."""
    text = str(error)
    return (
        "OpenGL platform library has not been loaded" in text
        or "valid OpenGL context" in text
        or (type(error).__name__ == "GLFWError")
        or "No OpenGL rendering backend" in text
    )


def render_error(error: BaseException) -> RuntimeError:
    """A one-line RuntimeError for a rendering failure that a MUJOCO_GL setting fixes."""
    backend = chosen() or os.environ.get("MUJOCO_GL") or "unset"
    return RuntimeError(
        f"rendering failed: mujoco found no OpenGL context (MUJOCO_GL={backend}; unset on a "
        f"machine without EGL or OSMesa means glfw, which needs a display): {GL_HINT}"
    )
