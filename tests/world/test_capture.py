"""Capture rules on scripted scenes, decided from MuJoCo contacts."""

import numpy as np
import pytest

from cone_mj.tasks import get_task
from cone_mj.world import iteration
from cone_mj.world.config import PHYSICS
from tests.world.helpers import scene

R = 0.0275
SIDE = 1.0
WALL = SIDE / 2

pytestmark = pytest.mark.parametrize("physics", PHYSICS)


def _run(poses, commands, n_pred, rule, k, physics, iterations=15):
    """Hold commands; return the capture decision of the last iteration."""
    task = get_task("validation", task_id=3, arena_side=SIDE, physics=physics)
    world, sim, _ = scene(poses, n_pred, 1, arena_side=SIDE, physics=physics)
    cmd = np.asarray(commands, float)[None]
    for _ in range(iterations):
        start = iteration.begin(world, sim, cmd[:, :n_pred], cmd[:, n_pred:])
        sim.step(world.cfg.n_substeps)
        info = iteration.finish(world, sim, start, rule, k, task.capture_eps)
    return info


def test_prey_pinned_to_a_wall_by_two_predators_is_immobilized(physics):
    prey = (WALL - R - 0.001, 0.0, 0.0)
    a = (WALL - 3 * R - 0.005, 0.03, 0.0)
    b = (WALL - 3 * R - 0.005, -0.03, 0.0)
    info = _run([a, b, prey], [[1, 1], [1, 1], [0, 0]], 2, "immobilized", 2, physics)
    assert info.touching.sum() == 2
    assert info.captured.all()


def test_single_pusher_captures_by_collision_not_by_immobilized(physics):
    pusher = (-0.2, 0.0, 0.0)
    prey = (-0.2 + 2 * R + 0.002, 0.0, 0.0)
    cmd = [[1, 1], [0, 0]]
    assert _run([pusher, prey], cmd, 1, "collision", 1, physics).captured.all()
    info = _run([pusher, prey], cmd, 1, "immobilized", 2, physics)
    assert info.touching.sum() == 1 and not info.captured.any()


def test_a_prey_pushed_by_one_predator_slides(physics):
    """One predator driving into a still prey in the open pushes it along (it is not held)."""
    task = get_task("validation", task_id=3, arena_side=SIDE, physics=physics)
    world, sim, _ = scene(
        [(-0.3, 0.0, 0.0), (-0.3 + 2 * R + 0.002, 0.0, 0.0)], 1, 1, arena_side=SIDE, physics=physics
    )
    cmd = np.array([[[1.0, 1.0], [0.0, 0.0]]])
    moved = []
    for _ in range(10):
        start = iteration.begin(world, sim, cmd[:, :1], cmd[:, 1:])
        sim.step(world.cfg.n_substeps)
        info = iteration.finish(world, sim, start, "immobilized", 1, task.capture_eps)
        moved.append(info.moved[0, 1])
    assert info.touching.all()
    assert min(moved[3:]) > task.capture_eps, moved  # pushed faster than the immobile threshold


def test_three_predators_around_a_prey_satisfy_k3(physics):
    centre = np.array([0.0, 0.0])
    poses = []
    for ang in (0.0, 2 * np.pi / 3, 4 * np.pi / 3):
        p = centre + (2 * R + 0.003) * np.array([np.cos(ang), np.sin(ang)])
        poses.append((p[0], p[1], ang + np.pi))  # facing the prey
    poses.append((0.0, 0.0, 0.0))
    info = _run(poses, [[1, 1]] * 3 + [[0, 0]], 3, "immobilized", 3, physics, 8)
    assert info.touching.sum() == 3
    assert info.captured.all()
    assert _run(poses, [[1, 1]] * 3 + [[0, 0]], 3, "contact_k", 3, physics, 8).captured.all()


def test_prey_far_from_everyone_is_free(physics):
    info = _run([(-0.3, -0.3, 0.0), (0.3, 0.3, 0.0)], [[0, 0], [0, 0]], 1, "collision", 1, physics, 2)
    assert not info.touching.any() and not info.captured.any()
