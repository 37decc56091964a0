"""Sensors read once per iteration equal a full mj_forward with every sensor on, at the same state."""

import copy

import mujoco
import numpy as np
import pytest

from cone_mj.control import HeuristicPredator
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task
from cone_mj.world.config import PHYSICS
from cone_mj.world.sensors import ir_readings


def _reference(model, layout, qpos):
    """IR readings (R, 8) and shell contacts (n_pred, n_prey) from mj_forward with sensors on."""
    ref = copy.copy(model)
    ref.opt.disableflags = 0
    data = mujoco.MjData(ref)
    data.qpos[:] = qpos
    mujoco.mj_forward(ref, data)
    ir = ir_readings(data.sensordata[layout.ir_adr], 0.22)
    shells = {g: k for k, g in enumerate(layout.shell_geom)}
    n_pred, n_prey = layout.contact_adr.shape
    touching = np.zeros((n_pred, n_prey), bool)
    for c in data.contact[: data.ncon]:
        a, b = sorted((shells.get(c.geom1, -1), shells.get(c.geom2, -1)))
        if a >= 0 and a < n_pred <= b:
            touching[a, b - n_pred] = True
    return ir, touching


@pytest.mark.parametrize("physics", PHYSICS)
def test_readings_equal_a_full_forward_at_the_read_state(physics):
    """Heuristic predators in a small arena (many contacts): every iteration's IR and contacts match."""
    task = get_task("pursuit", team_type=2, arena_side=0.7, iterations=60, physics=physics)
    ev = Evaluator(task, n_epochs=1, prey="braitenberg")
    trace = ev.rollout(HeuristicPredator(), seeds=[0, 1], epochs=[0, 0], trace=True).trace
    model, layout = ev.world.model, ev.world.layout
    contacts = 0
    for t in range(task.iterations - 1):
        for b in range(2):
            ir, touching = _reference(model, layout, trace["qpos"][t, b])
            assert np.array_equal(trace["ir"][t + 1, b], ir), (t, b)  # observed at the start of t + 1
            assert np.array_equal(trace["touching"][t, b], touching), (t, b)
            contacts += touching.sum()
    assert contacts > 0  # the scene did test contacts
