"""Rendering: any frame size, and one clear line when mujoco was imported before cone_mj without MUJOCO_GL."""

import os
import subprocess
import sys

import cone_mj

LATE_IMPORT = """
import warnings
import mujoco, dm_control.mujoco
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    import cone_mj
print("WARNING", caught[0].message if caught else None)
env = cone_mj.load("pursuit", team_type=2, seed=0, prey="braitenberg")
try:
    env.physics.render(32, 32)
except RuntimeError as e:
    print("ERROR", e)
"""


def test_frames_larger_than_the_model_buffer():
    env = cone_mj.load("pursuit", team_type=2, seed=0, prey="braitenberg")
    assert env.physics.render(64, 64).shape == (64, 64, 3)
    assert env.physics.render(1100, 1300, camera_id="top").shape == (1100, 1300, 3)


def test_mujoco_imported_first_without_mujoco_gl_says_how_to_fix_it():
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    out = subprocess.run([sys.executable, "-c", LATE_IMPORT], env=env, capture_output=True, text=True, timeout=120)
    lines = dict(line.split(" ", 1) for line in out.stdout.splitlines() if line.startswith(("WARNING", "ERROR")))
    assert "mujoco was imported before cone_mj with MUJOCO_GL unset" in lines["WARNING"]
    assert lines["ERROR"].startswith("rendering failed: mujoco found no OpenGL context")
    assert "set MUJOCO_GL=egl" in lines["ERROR"]
