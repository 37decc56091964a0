"""A state set by hand, through any of dm_control's paths, is observed as MuJoCo's sensor stage would read
it."""

import copy

import mujoco
import numpy as np
import pytest

import cone_mj
from cone_mj.world.builder import SENSORS_OFF
from cone_mj.world.config import PHYSICS, ROBOT_RADIUS, SENSOR_RANGE
from cone_mj.world.pose import POSES
from cone_mj.world.sensors import ir_readings
from cone_mj.world.sim import DataSim

R = ROBOT_RADIUS
WALL_GAP, ROBOT_GAP, OVERLAP = 0.06, 0.1, 0.002  # m: predator_0 to the north wall, predator_1 to predator_0
TOL = 1e-9
# team type 2 in a 1 m arena: predator_0's left IR (ir_0, +90 deg) faces the north wall (y = 0.5) at WALL_GAP,
# predator_1's ir_0 faces predator_0 at ROBOT_GAP (and predator_0's ir_5, -90 deg, faces predator_1),
# the prey overlaps predator_2's front by OVERLAP (a touch) and shines into its front light sensor
Y0 = 0.5 - R - WALL_GAP
SCENE = np.array(
    [
        [0.1, Y0, 0.0],
        [0.1, Y0 - 2 * R - ROBOT_GAP, 0.0],
        [-0.25, -0.2, 0.0],
        [-0.25 + 2 * R - OVERLAP, -0.2, np.pi],
    ]
)


def _reset_context(physics, qpos):
    with physics.reset_context():  # dm_control's way: mj_resetData, the edit, then mj_forward
        physics.data.qpos[:] = qpos


def _physics_forward(physics, qpos):
    physics.data.qpos[:] = qpos
    physics.forward()


def _mj_forward(physics, qpos):
    physics.data.qpos[:] = qpos
    mujoco.mj_forward(physics.model.ptr, physics.data.ptr)


def _bare_write(physics, qpos):
    physics.data.qpos[:] = qpos  # nothing called afterwards


PATHS = {
    "reset_context": _reset_context,
    "physics.forward": _physics_forward,
    "mj_forward": _mj_forward,
    "bare qpos write": _bare_write,
}


def _env(physics):
    """An environment a few steps into an episode, so that its sensordata holds another state's readings."""
    env = cone_mj.load("pursuit", team_type=2, seed=0, arena_side=1.0, prey="braitenberg", physics=physics)
    env.reset()
    for _ in range(3):
        env.step(np.full((3, 2), 0.5))
    return env


def _scene_qpos(env) -> np.ndarray:
    """The physics' qpos with the robots moved to SCENE."""
    lay = env.task.world.layout
    qpos = env.physics.data.qpos.copy()[None]
    POSES[env.task.spec.world.physics](lay.qpos_adr, lay.dof_adr).write(qpos, SCENE[None])
    return qpos[0]


def reference(env) -> dict:
    """What a fresh MjData of the same model with the sensor stage on reads at the physics' qpos and qvel."""
    model = copy.copy(env.physics.model.ptr)
    model.opt.disableflags &= ~SENSORS_OFF
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = env.physics.data.qpos, env.physics.data.qvel
    mujoco.mj_forward(model, data)
    world, n = env.task.world, env.task.spec.n_predators
    o = world.observe(DataSim(model, data))
    return dict(
        ir=ir_readings(data.sensordata[world.layout.ir_adr], SENSOR_RANGE)[:n],
        light=o.light[0],
        state=np.concatenate([o.pose[0], o.velocity[0]], axis=-1),
        sensordata=data.sensordata.copy(),
        touching=data.sensordata[world.layout.contact_adr] < 0,
    )


def errors(env) -> dict:
    """Max abs difference of each reading of the task (and of the physics' sensordata) from the reference."""
    obs, ref = env.task.get_observation(env.physics), reference(env)
    out = {k: float(np.abs(obs[k] - ref[k]).max()) for k in ("ir", "light", "state")}
    out["sensordata"] = float(np.abs(env.physics.data.sensordata - ref["sensordata"]).max())
    out["touching"] = float(np.abs(env.task.touching(env.physics) ^ ref["touching"]).max())
    return out


@pytest.fixture(scope="module", params=PHYSICS)
def physics(request):
    return request.param


@pytest.mark.parametrize("path", PATHS)
def test_every_reading_follows_a_state_set_by_hand(physics, path):
    """IR, light, state, touch and every sensordata value equal the sensor stage's at the new qpos."""
    env = _env(physics)
    PATHS[path](env.physics, _scene_qpos(env))
    err = errors(env)
    assert max(err.values()) <= TOL, err


@pytest.mark.parametrize("path", PATHS)
def test_the_scene_reads_its_measured_gaps(physics, path):
    """The rays facing the wall and the robot read 1 - gap/range; the prey is touched and seen."""
    env = _env(physics)
    PATHS[path](env.physics, _scene_qpos(env))
    obs = env.task.get_observation(env.physics)
    ir = obs["ir"]
    np.testing.assert_allclose(ir[0, 0], 1 - WALL_GAP / SENSOR_RANGE, rtol=0, atol=TOL)
    np.testing.assert_allclose([ir[1, 0], ir[0, 5]], 1 - ROBOT_GAP / SENSOR_RANGE, rtol=0, atol=TOL)
    assert env.task.touching(env.physics).tolist() == [[False], [False], [True]]
    assert obs["light"][2, 2] == 1.0 and obs["light"][:2].max() == 0.0  # the prey in front of predator_2 only


def test_reset_context_no_longer_reads_one_on_every_ray(physics):
    """Before: with the sensor stage off, reset_context left sensordata zeroed, so every IR read 1.0."""
    env = _env(physics)
    _reset_context(env.physics, _scene_qpos(env))
    ir = env.task.get_observation(env.physics)["ir"]
    assert not np.any(ir == 1.0)
    assert np.array_equal(ir, reference(env)["ir"])


def test_readings_follow_again_after_a_step_and_a_second_edit(physics):
    """The edit's readings are not cached past a step, nor the step's past another edit."""
    env = _env(physics)
    for path in PATHS.values():
        path(env.physics, _scene_qpos(env))
        assert max(errors(env).values()) <= TOL
        env.step(np.full((3, 2), -0.3))
        assert max(errors(env).values()) <= TOL
