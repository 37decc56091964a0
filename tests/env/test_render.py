"""Rendering: any frame size, a first render that works whatever was imported first, one line when it cannot."""

import os
import subprocess
import sys

import pytest

import cone_mj

SCRIPT = """
import sys, warnings
if sys.argv[1] == "mujoco first":
    import mujoco, dm_control.mujoco
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    import cone_mj
print("WARNING", caught[0].message if caught else None)
env = cone_mj.load("pursuit", team_type=2, seed=0, prey="braitenberg")
try:
    print("FRAME", env.physics.render(32, 32).shape)
except RuntimeError as e:
    print("ERROR", e)
"""


def _render(first: str, **extra) -> dict[str, str]:
    """WARNING, FRAME or ERROR lines of SCRIPT run without a display and without MUJOCO_GL (plus extra)."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    out = subprocess.run([sys.executable, "-c", SCRIPT, first], env={**env, **extra}, capture_output=True, text=True,
                         timeout=120)
    return dict(line.split(" ", 1) for line in out.stdout.splitlines() if line.startswith(("WARNING", "FRAME", "ERROR")))


def test_frames_larger_than_the_model_buffer():
    env = cone_mj.load("pursuit", team_type=2, seed=0, prey="braitenberg")
    assert env.physics.render(64, 64).shape == (64, 64, 3)
    assert env.physics.render(1100, 1300, camera_id="top").shape == (1100, 1300, 3)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="EGL is the Linux default")
def test_mujoco_imported_first_without_mujoco_gl_still_renders():
    """Before, the backend was fixed at mujoco's import (glfw, needing a display); now the first render picks EGL."""
    lines = _render("mujoco first")
    assert lines["WARNING"] == "None"
    assert lines.get("FRAME") == "(32, 32, 3)", lines


def test_a_backend_that_cannot_render_is_told_in_one_line():
    """MUJOCO_GL=glfw without a display: the first render fails with one line saying what to set."""
    lines = _render("mujoco first", MUJOCO_GL="glfw")
    assert lines["ERROR"].startswith("rendering failed: mujoco found no OpenGL context"), lines
    assert "set MUJOCO_GL=egl" in lines["ERROR"]


@pytest.mark.parametrize("value,expect", [("disable", "MUJOCO_GL=disable turns rendering off"),
                                          ("nonsense", "MUJOCO_GL='nonsense' could not be loaded")])
def test_a_mujoco_gl_that_cannot_render_is_refused_in_one_line(value, expect):
    lines = _render("cone_mj first", MUJOCO_GL=value)
    assert lines["ERROR"].startswith("rendering failed: ") and expect in lines["ERROR"], lines
