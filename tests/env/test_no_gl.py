"""No OpenGL library in the process until something renders; the first render loads the chosen backend.
A MUJOCO_GL set before mujoco's import is mujoco's own: cone_mj patches no other package (issue 38)."""

import json
import os
import subprocess
import sys

import pytest

GL_LIBS = ("libEGL", "libOSMesa", "libGL")  # libGL also covers libGLX and libGLdispatch

SCRIPT = """
import json, os, sys
import numpy as np
if sys.argv[1] == "mujoco first":
    import mujoco, dm_control.mujoco
import cone_mj
from cone_mj.control import HeuristicPredator
from cone_mj.env.gym import PursuitGymEnv
from cone_mj.env.pettingzoo import PursuitParallelEnv
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task

def mapped():
    return sorted({line.rsplit("/", 1)[-1].strip() for line in open("/proc/self/maps") if "/" in line})

imported = mapped()

kw = dict(team_type=2, seed=0, prey="braitenberg", iterations=5)
env = cone_mj.load("pursuit", **kw)
env.reset()
env.step(np.zeros((3, 2)))
gym_env = PursuitGymEnv("pursuit", **kw)
gym_env.reset(seed=0)
gym_env.step(gym_env.action_space.sample())
pz = PursuitParallelEnv("pursuit", **kw)
pz.reset(seed=0)
pz.step({a: np.zeros(2) for a in pz.agents})
task = get_task("pursuit", team_type=2, iterations=5)
ev = Evaluator(task, n_epochs=1, prey="braitenberg")
ev.evaluate(np.zeros((2, 3, 144)), np.array([0, 1], np.uint64))
ev.rollout(HeuristicPredator(), [0], [0])
before = mapped()
frame = env.physics.render(32, 32)
after = mapped()
print(json.dumps(dict(imported=imported, before=before, after=after, shape=frame.shape,
                      mujoco_gl=os.environ.get("MUJOCO_GL"))))
"""


def _run(case: str, mujoco_gl: str | None) -> dict:
    """The GL libraries mapped before and after the first render of SCRIPT, its frame shape and MUJOCO_GL."""
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY")
    }
    if mujoco_gl is not None:
        env["MUJOCO_GL"] = mujoco_gl
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT, case], env=env, capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout.strip().splitlines()[-1])
    gl = {k: [n for n in got[k] if n.startswith(GL_LIBS)] for k in ("imported", "before", "after")}
    return {**got, **gl}


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/maps")
@pytest.mark.parametrize("case", ["cone_mj first", "mujoco first"])
def test_loading_resetting_and_stepping_every_face_maps_no_gl_library(case):
    """dm_control, Gymnasium, PettingZoo and the evaluator map none; the first render then loads EGL."""
    got = _run(case, None)
    assert got["before"] == [], got
    assert any(n.startswith("libEGL") for n in got["after"]), got  # the check sees a mapped library
    assert got["shape"] == [32, 32, 3] and got["mujoco_gl"] == "egl"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/maps")
def test_a_mujoco_gl_set_before_mujocos_import_is_mujocos_own_and_cone_mj_maps_nothing_more():
    """MUJOCO_GL=egl: mujoco and dm_control load EGL when imported, as they do without cone_mj; loading,
    stepping and the evaluator then map no further GL library, and the first render uses it."""
    got = _run("mujoco first", "egl")
    assert any(n.startswith("libEGL") for n in got["imported"]) and got["before"] == got["imported"], got
    assert got["shape"] == [32, 32, 3] and got["mujoco_gl"] == "egl"


DIRECT = """
import os
import cone_mj, mujoco
from cone_mj.core import gl
from cone_mj.world.config import WorldConfig
from cone_mj.world.world import World
print(mujoco.GLContext.__module__)
model = World(WorldConfig()).model
data = mujoco.MjData(model)
mujoco.mj_forward(model, data)
gl.ensure_backend()
with mujoco.Renderer(model, 24, 24) as r:
    r.update_scene(data)
    print(r.render().shape, os.environ.get("MUJOCO_GL"))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="EGL is the Linux default")
def test_a_plain_mujoco_renderer_is_mujocos_own_until_cone_mj_chooses_the_backend():
    """import cone_mj leaves mujoco's import-time choice (glfw without MUJOCO_GL); once cone_mj's first render
    (here gl.ensure_backend) chose EGL, a plain mujoco.Renderer renders with it too."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    out = subprocess.run([sys.executable, "-c", DIRECT], env=env, capture_output=True, text=True, timeout=120)
    assert out.stdout.split() == ["mujoco.glfw", "(24,", "24,", "3)", "egl"], out.stderr


def test_the_default_is_egl_then_osmesa_then_mujocos_own(monkeypatch):
    from cone_mj.core import gl

    monkeypatch.setattr(sys, "platform", "linux")
    for installed, expect in ((("EGL", "OSMesa"), "egl"), (("OSMesa",), "osmesa"), ((), None)):
        monkeypatch.setattr(
            gl.ctypes.util, "find_library", lambda name, have=installed: name if name in have else None
        )
        assert gl.default_backend() == expect


@pytest.mark.parametrize(
    "name,expect",
    [
        ("off", "MUJOCO_GL=off turns rendering off"),
        ("osmesa", "MUJOCO_GL=osmesa needs libOSMesa, which is not installed"),
    ],
)
def test_a_backend_that_cannot_render_is_refused_in_one_line(monkeypatch, name, expect):
    from cone_mj.core import gl

    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.setattr(gl.ctypes.util, "find_library", lambda lib: None)
    with pytest.raises(RuntimeError, match=expect) as e:
        gl.check_backend(name)
    assert "\n" not in str(e.value) and "set MUJOCO_GL=egl" in str(e.value)
