"""Capture rules on scripted scenes, decided from MuJoCo contacts."""

import numpy as np

from cone_mj.tasks import get_task
from cone_mj.world import iteration
from tests.world.helpers import scene

R = 0.0275
SIDE = 1.0
WALL = SIDE / 2


def _run(poses, commands, n_pred, rule, k, iterations=15):
    """Hold commands; return the capture decision of the last iteration."""
    task = get_task("validation", task_id=3, arena_side=SIDE)
    world, sim, _ = scene(poses, n_pred, 1, arena_side=SIDE)
    cmd = np.asarray(commands, float)[None]
    for _ in range(iterations):
        start = iteration.begin(world, sim, cmd[:, :n_pred], cmd[:, n_pred:])
        sim.step(world.cfg.n_substeps)
        info = iteration.finish(world, sim, start, rule, k, task.capture_eps)
    return info


def test_prey_pinned_to_a_wall_by_two_predators_is_immobilized():
    prey = (WALL - R - 0.001, 0.0, 0.0)
    a = (WALL - 3 * R - 0.005, 0.03, 0.0)
    b = (WALL - 3 * R - 0.005, -0.03, 0.0)
    info = _run([a, b, prey], [[1, 1], [1, 1], [0, 0]], 2, "immobilized", 2)
    assert info.touching.sum() == 2
    assert info.captured.all()


def test_single_pusher_captures_by_collision_not_by_immobilized():
    pusher = (-0.2, 0.0, 0.0)
    prey = (-0.2 + 2 * R + 0.002, 0.0, 0.0)
    cmd = [[1, 1], [0, 0]]
    assert _run([pusher, prey], cmd, 1, "collision", 1).captured.all()
    info = _run([pusher, prey], cmd, 1, "immobilized", 2)
    assert info.touching.sum() == 1 and not info.captured.any()


def test_three_predators_around_a_prey_satisfy_k3():
    centre = np.array([0.0, 0.0])
    poses = []
    for ang in (0.0, 2 * np.pi / 3, 4 * np.pi / 3):
        p = centre + (2 * R + 0.003) * np.array([np.cos(ang), np.sin(ang)])
        poses.append((p[0], p[1], ang + np.pi))  # facing the prey
    poses.append((0.0, 0.0, 0.0))
    info = _run(poses, [[1, 1]] * 3 + [[0, 0]], 3, "immobilized", 3, 8)
    assert info.touching.sum() == 3
    assert info.captured.all()
    assert _run(poses, [[1, 1]] * 3 + [[0, 0]], 3, "contact_k", 3, 8).captured.all()


def test_prey_far_from_everyone_is_free():
    info = _run([(-0.3, -0.3, 0.0), (0.3, 0.3, 0.0)], [[0, 0], [0, 0]], 1, "collision", 1, 2)
    assert not info.touching.any() and not info.captured.any()
