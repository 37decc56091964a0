"""Wheels, speeds and stability of the Khepera model under MuJoCo contacts."""

import mujoco
import numpy as np
import pytest

from cone_mj.world.config import PHYSICS, ROBOT_RADIUS, WorldConfig
from tests.world.helpers import drive, scene

pytestmark = pytest.mark.parametrize("physics", PHYSICS)


def _speed(prey: bool, **cfg):
    poses = [(-1.0, -1.0, 0.0), (-1.0, 0.5, 0.0)]
    world, sim, _ = scene(poses, 1, 1, arena_side=4.0, **cfg)
    cmd = np.ones((2, 2))
    traj = drive(world, sim, cmd, 30)
    robot = 1 if prey else 0
    # steady state: the last 10 iterations
    dist = np.hypot(*(traj[-1, robot, :2] - traj[-11, robot, :2]))
    lateral = abs(traj[-1, robot, 1] - traj[0, robot, 1])
    return dist / (10 * world.cfg.iteration_time), lateral


def test_full_forward_reaches_top_speed_in_a_straight_line(physics):
    """A predator at full command drives at its top speed +-10 % and keeps its line."""
    for top in (0.5, 0.3):
        speed, lateral = _speed(prey=False, predator_speed=top, physics=physics)
        assert abs(speed - top) <= 0.1 * top, (top, speed)
        assert lateral < 0.01


def test_prey_is_twenty_percent_faster(physics):
    pred, _ = _speed(prey=False, physics=physics)
    prey, _ = _speed(prey=True, physics=physics)
    assert abs(prey / pred - 1.2) < 0.03, (prey, pred)


def test_opposite_wheels_spin_in_place(physics):
    """Opposite wheel commands turn the robot without moving its centre."""
    world, sim, _ = scene([(0.0, 0.0, 0.0), (1.0, 1.0, 0.0)], 1, 1, arena_side=4.0, physics=physics)
    traj = drive(world, sim, [[-1.0, 1.0], [0.0, 0.0]], 50)
    drift = np.hypot(*traj[-1, 0, :2])
    turned = np.abs(np.diff(np.unwrap(traj[:, 0, 2]))).sum()
    assert drift < 0.01, drift
    assert turned > 2 * np.pi  # at least one full turn in 5 s


def test_random_commands_into_walls_and_each_other_stay_physical(physics):
    """10,000 iterations of random commands in a crowded 1 m arena: no NaN, nobody escapes or tips,
    and no robot sinks into another deeper than one 0.02 s step of the top closing speed (22 mm).

    Measured worst overlaps (centre distance below 2 radii): wheels 12.1 mm, planar 22.8 mm
    (docs/world.md)."""
    cfg = WorldConfig(n_predators=6, n_prey=2, arena_side=1.0, physics=physics)
    rng = np.random.default_rng(0)
    from cone_mj.world.sim import DataSim
    from cone_mj.world.world import World

    world = World(cfg)
    data = mujoco.MjData(world.model)
    sim = DataSim(world.model, data)
    world.place(sim, world.sample_starts(rng)[None])
    half = cfg.arena_side / 2
    worst_tilt, worst_out, worst_overlap = 1.0, 0.0, 0.0
    pairs = np.triu_indices(cfg.n_robots, 1)
    for it in range(10_000):
        if it % 20 == 0:  # new random commands, half of the robots flat out
            cmd = rng.uniform(-1, 1, (1, cfg.n_robots, 2))
            cmd[:, rng.random(cfg.n_robots) < 0.5] = 1.0
        world.command(sim, cmd)
        sim.step(cfg.n_substeps)
        worst_tilt = min(worst_tilt, world.upright(sim).min())
        xy = world.poses(sim)[0, :, :2]
        worst_out = max(worst_out, np.abs(xy).max())
        gap = np.hypot(*(xy[pairs[0]] - xy[pairs[1]]).T) - 2 * ROBOT_RADIUS
        worst_overlap = max(worst_overlap, -gap.min())
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0
    assert worst_out < half, worst_out
    assert worst_tilt > 0.8, f"a robot tilted to cos={worst_tilt:.2f}"
    assert worst_overlap < 0.025, f"two robots overlapped by {worst_overlap * 1000:.1f} mm"
