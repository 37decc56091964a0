"""`import cone_mj` and importing each face change nothing in other packages (issue 38): sys.meta_path,
os.environ, and the mujoco, dm_control and OpenGL modules stay as those packages made them; the OpenGL
backend is chosen at the first render (tests/env/test_no_gl.py). Each case runs in a fresh interpreter."""

import json
import os
import subprocess
import sys

FACES = (
    "cone_mj",
    "cone_mj.env",
    "cone_mj.env.gym",
    "cone_mj.env.pettingzoo",
    "cone_mj.env.vector",
    "cone_mj.env.sb3",
    "cone_mj.evaluate.evaluator",
    "cone_mj.world.render",
    "cone_mj.analysis.video",
    "cone_mj.play",
    "cone_mj.experiment.cli",
    "cone_mj.__main__",
)

SCRIPT = """
import importlib, json, os, sys
OTHERS = ("mujoco", "dm_control", "OpenGL")
def backends():
    gl_context = sys.modules.get("mujoco.rendering.classic.gl_context")
    render = sys.modules.get("dm_control._render")
    return [getattr(sys.modules.get("mujoco"), "GLContext", None), getattr(gl_context, "GLContext", None),
            getattr(render, "Renderer", None), getattr(render, "BACKEND", None)]
def named(values):
    return [v if v is None or isinstance(v, str) else f"{v.__module__}.{v.__qualname__}" for v in values]
def state():
    finders = [f for f in sys.meta_path if type(f).__name__ != "GymnasiumFinder"]  # the .pth's, at start
    modules = {n: m for n, m in sys.modules.items() if n.split(".")[0] in OTHERS}
    return finders, dict(os.environ), modules, backends()
def imports(names):
    for name in names:
        try:
            importlib.import_module(name)
        except Exception:  # a face whose extra is not installed (MissingDependency), a module not for import
            pass
case, names = sys.argv[1], json.loads(sys.argv[2])
if case == "others first":
    import mujoco, dm_control.mujoco, gymnasium, pettingzoo
finders, environ, modules, before = state()
imports(names)
finders2, environ2, modules2, after = state()
if case == "others first":
    assert finders2 == finders, (finders, finders2)
    assert environ2 == environ, set(environ.items()) ^ set(environ2.items())
    assert all(modules2[n] is m for n, m in modules.items()), "a module of mujoco or dm_control was replaced"
    assert all(a is b for a, b in zip(after, before)), (before, after)
others = [n for n in sys.modules if n.split(".")[0] not in ("cone_mj", "cone_mj_registration", "__main__")]
print(json.dumps(dict(finders=[type(f).__name__ for f in finders2], environ=environ2, backends=named(after),
                      opengl=[n for n in modules2 if n.split(".")[0] == "OpenGL"], others=others)))
"""


def _run(case: str, names) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, case, json.dumps(list(names))],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_importing_cone_mj_and_its_faces_after_mujoco_changes_nothing_of_theirs():
    """mujoco, dm_control, gymnasium and pettingzoo imported first: the same finders, environment, modules and
    backend classes after importing cone_mj and every face, and no OpenGL."""
    assert _run("others first", FACES)["opengl"] == []


def test_importing_cone_mj_and_its_faces_first_does_what_importing_their_dependencies_does():
    """cone_mj and its faces first: the finders, environment and backend choice are those of importing the
    same other packages alone (what they do at import is theirs), and no OpenGL."""
    got = _run("cone_mj first", FACES)
    plain = _run("plain", got["others"])
    assert got["opengl"] == plain["opengl"] == [] and got["backends"] == plain["backends"]
    assert got["finders"] == plain["finders"] and got["environ"] == plain["environ"]
