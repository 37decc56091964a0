"""Rendering: any frame size, a first render that works whatever was imported first, one line when it
cannot."""

import os
import subprocess
import sys

import pytest

import cone_mj

SCRIPT = """
import os, sys, warnings
if sys.argv[1] == "mujoco first":
    import mujoco, dm_control.mujoco
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    import cone_mj
print("WARNING", caught[0].message if caught else None)
env = cone_mj.load("pursuit", team_type=2, seed=0, prey="braitenberg")
if len(sys.argv) > 2:  # a MUJOCO_GL set after mujoco's import, before the first render
    os.environ["MUJOCO_GL"] = sys.argv[2]
try:
    print("FRAME", env.physics.render(32, 32).shape)
except RuntimeError as e:
    print("ERROR", e)
"""


def _render(first: str, *late: str, **extra) -> dict[str, str]:
    """WARNING, FRAME or ERROR lines of SCRIPT run without a display and without MUJOCO_GL (plus extra;
    `late`: the MUJOCO_GL set after the imports)."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    cmd = [sys.executable, "-c", SCRIPT, first, *late]
    out = subprocess.run(cmd, env={**env, **extra}, capture_output=True, text=True, timeout=120)
    return dict(
        line.split(" ", 1)
        for line in out.stdout.splitlines()
        if line.startswith(("WARNING", "FRAME", "ERROR"))
    )


def test_frames_larger_than_the_model_buffer():
    env = cone_mj.load("pursuit", team_type=2, seed=0, prey="braitenberg")
    assert env.physics.render(64, 64).shape == (64, 64, 3)
    assert env.physics.render(1100, 1300, camera_id="top").shape == (1100, 1300, 3)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="EGL is the Linux default")
def test_mujoco_imported_first_without_mujoco_gl_still_renders():
    """Before, the backend was fixed at mujoco's import (glfw, needing a display); now the first render picks
    EGL."""
    lines = _render("mujoco first")
    assert lines["WARNING"] == "None"
    assert lines.get("FRAME") == "(32, 32, 3)", lines


def test_a_backend_that_cannot_render_is_told_in_one_line():
    """MUJOCO_GL=glfw without a display: the first render fails with one line saying what to set."""
    lines = _render("mujoco first", MUJOCO_GL="glfw")
    assert lines["ERROR"].startswith("rendering failed: mujoco found no OpenGL context"), lines
    assert "set MUJOCO_GL=egl" in lines["ERROR"]


@pytest.mark.parametrize(
    "value,late,expect",
    [
        ("disable", False, "MUJOCO_GL=disable turns rendering off"),
        ("nonsense", True, "MUJOCO_GL='nonsense' could not be loaded"),
    ],
)
def test_a_mujoco_gl_that_cannot_render_is_refused_in_one_line(value, late, expect):
    lines = _render("cone_mj first", value) if late else _render("cone_mj first", MUJOCO_GL=value)
    assert lines["ERROR"].startswith("rendering failed: ") and expect in lines["ERROR"], lines


def test_an_unknown_mujoco_gl_before_mujocos_import_is_mujocos_own_refusal():
    """cone_mj patches no import (issue 38): mujoco itself refuses the value when it is imported."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    cmd, env = [sys.executable, "-c", SCRIPT, "cone_mj first"], {**env, "MUJOCO_GL": "nonsense"}
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 1 and "invalid value for environment variable MUJOCO_GL: nonsense" in out.stderr
