"""mujoco's and dm_control's OpenGL backend modules imported with no backend, so no GL library loads before a render.

`defer()` (run by `import cone_mj`) puts a finder first on sys.meta_path for
the two modules that read MUJOCO_GL when imported
(`gl.BACKEND_MODULES`). Each is found and executed as usual, but with
MUJOCO_GL=disable for the time of its execution (so it loads nothing), and
then gets a stand-in for its context class that, when first called, runs
`gl.ensure_backend()` (which re-imports the module with the chosen backend)
and returns the real context. So a render through cone_mj, mujoco.Renderer
or dm_control, whichever comes first, chooses the backend; os.environ is
left as the user set it. Nothing happens when the modules were imported
before cone_mj, or when the user's MUJOCO_GL turns rendering off.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import os
import sys

from cone_mj.core import gl


def defer() -> None:
    """Install the finder once, unless MUJOCO_GL turns rendering off."""
    if os.environ.get("MUJOCO_GL", "").strip().lower() in gl.DISABLED:
        return
    if not any(isinstance(f, DeferringFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, DeferringFinder())


class DeferringFinder(importlib.abc.MetaPathFinder):
    """Finds gl.BACKEND_MODULES as the path finder does, and runs them with no backend until one is chosen."""

    def find_spec(self, fullname, path, target=None):
        if fullname not in gl.BACKEND_MODULES or gl.chosen() is not None:
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path, target)
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return None
        run = spec.loader.exec_module

        def exec_module(module):
            if gl.chosen() is not None:  # a re-import by ensure_backend: the real thing
                return run(module)
            saved = os.environ.get("MUJOCO_GL")
            os.environ["MUJOCO_GL"] = "disable"
            try:
                run(module)
            finally:
                if saved is None:
                    os.environ.pop("MUJOCO_GL", None)
                else:
                    os.environ["MUJOCO_GL"] = saved
            STAND_INS[fullname](module)

        spec.loader.exec_module = exec_module
        return spec


def _mujoco_stand_in(module) -> None:
    """gl_context.GLContext: choose the backend at the first context, then the backend's own class."""

    def GLContext(*args, **kwargs):  # noqa: N802 (stands in for a class)
        gl.ensure_backend()
        real = getattr(module, "GLContext", None)
        if real is None or real is GLContext:
            raise RuntimeError(f"rendering failed: MUJOCO_GL={gl.chosen()!r} gives mujoco no OpenGL context: "
                               f"{gl.GL_HINT}")
        return real(*args, **kwargs)

    module.GLContext = GLContext


def _dm_control_stand_in(module) -> None:
    """dm_control._render.Renderer: choose the backend at the first context, then the backend's own class."""

    def Renderer(*args, **kwargs):  # noqa: N802 (stands in for a class)
        gl.ensure_backend()
        if module.Renderer is Renderer:
            raise RuntimeError(f"rendering failed: MUJOCO_GL={gl.chosen()!r} gives dm_control no OpenGL context: "
                               f"{gl.GL_HINT}")
        return module.Renderer(*args, **kwargs)

    module.Renderer = Renderer


STAND_INS = {"mujoco.rendering.classic.gl_context": _mujoco_stand_in, "dm_control._render": _dm_control_stand_in}
