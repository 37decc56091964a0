"""IR rangefinders and emulated light sensors against hand-placed scenes."""

import numpy as np
import pytest

from cone_mj.core.sensor_layout import LIGHT_ANGLES_DEG
from cone_mj.world.config import PHYSICS, ROBOT_RADIUS, SENSOR_RANGE
from cone_mj.world.sensors import light_readings
from tests.world.helpers import scene

SIDE = 2.0


@pytest.mark.parametrize("physics", PHYSICS)
@pytest.mark.parametrize("gap", [0.05, 0.11, 0.20, 0.30])
def test_ir_reading_of_a_wall_in_front(gap, physics):
    """A wall `gap` metres ahead of the body gives 1 - gap/0.22 on the forward sensors (0 beyond)."""
    x = SIDE / 2 - ROBOT_RADIUS - gap
    world, sim, _ = scene([(x, 0.0, 0.0), (-0.5, -0.5, 0.0)], 1, 1, arena_side=SIDE, physics=physics)
    ir = world.observe(sim).ir[0, 0]
    expected = max(0.0, 1 - gap / SENSOR_RANGE)
    # sensors 2 and 3 point at +-10 deg: their ray meets the wall at gap / cos(10 deg) + rim offset
    facing = ir[[2, 3]]
    assert np.allclose(facing, facing[0])
    assert facing[0] == pytest.approx(expected, abs=0.02)
    assert ir[[0, 5, 6, 7]].max() == 0.0  # side and rear sensors see nothing


@pytest.mark.parametrize("physics", PHYSICS)
def test_ir_sees_other_robots(physics):
    """A prey 0.1 m to the left of a predator lights the predator's left IR sensor."""
    world, sim, _ = scene(
        [(0.0, 0.0, 0.0), (0.0, 0.1 + 2 * ROBOT_RADIUS, 0.0)], 1, 1, arena_side=SIDE, physics=physics
    )
    ir = world.observe(sim).ir[0, 0]
    assert ir[0] == pytest.approx(1 - 0.1 / SENSOR_RANGE, abs=0.01)
    assert ir[5] == 0.0


@pytest.mark.parametrize("physics", PHYSICS)
@pytest.mark.parametrize("k", range(8))
@pytest.mark.parametrize("gap", [0.02, 0.15])
def test_light_sensor_covering_the_bearing_lights_alone(k, gap, physics):
    """A prey at sensor k's bearing, `gap` from the predator's rim, lights exactly sensor k with 1 - d/r."""
    heading = 0.3
    bearing = np.radians(LIGHT_ANGLES_DEG[k]) + 0.1
    centre = gap + 2 * ROBOT_RADIUS
    prey = centre * np.array([np.cos(heading + bearing), np.sin(heading + bearing)])
    world, sim, _ = scene(
        [(0.0, 0.0, heading), (prey[0], prey[1], 0.0)], 1, 1, arena_side=SIDE, physics=physics
    )
    light = world.observe(sim).light[0, 0]
    assert light[k] == pytest.approx(1 - gap / SENSOR_RANGE, abs=1e-6)
    assert np.count_nonzero(light) == 1


def test_nothing_beyond_light_range():
    pred = np.array([[[0.0, 0.0, 0.0]]])
    prey = np.array([[[SENSOR_RANGE + 2 * ROBOT_RADIUS + 0.01, 0.0]]])
    assert light_readings(pred, prey, SENSOR_RANGE, np.pi / 4).max() == 0.0


def test_light_takes_the_nearest_prey():
    pred = np.array([[[0.0, 0.0, 0.0]]])
    prey = np.array([[[0.1, 0.0], [0.15, 0.0]]])
    value = light_readings(pred, prey, SENSOR_RANGE, np.pi / 4)[0, 0, 2]
    assert value == pytest.approx(1 - (0.1 - 2 * ROBOT_RADIUS) / SENSOR_RANGE)


def test_prey_proximity_is_one_at_contact_and_zero_beyond_range():
    from cone_mj.world.sensors import prey_proximity

    pred = np.array([[[0.0, 0.0], [1.0, 0.0]]])
    prey = np.array([[[0.055, 0.0], [1.0, 0.055 + 0.11]]])  # touching predator 0; 0.11 m from predator 1
    assert np.allclose(prey_proximity(pred, prey, 0.22), [[1.0, 0.5]])
    assert np.allclose(prey_proximity(pred, prey + [[[5.0, 5.0]]], 0.22), [[0.0, 0.0]])
