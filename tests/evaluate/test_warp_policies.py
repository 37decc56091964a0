"""The device loop's heuristic predators, batched prey nets and sensory labeller (warp_kernels/policies.py)
against the host classes eval=local runs, on the same inputs: random states over several iterations and each
decision either side of its threshold. float32 kernels, float64 host: equal within 1e-5, decisions equal.
Marker gpu: Warp's CPU device (CONE_MJ_WARP_TESTS=1)."""

import types

import numpy as np
import pytest

from cone_mj.control import HeuristicPredator
from cone_mj.control.braitenberg import BraitenbergPrey
from cone_mj.control.nets import PreyNet
from cone_mj.core.seeds import PREY_SALT
from cone_mj.core.sensor_layout import IR_ANGLES_DEG
from cone_mj.tasks import get_task
from cone_mj.tasks.behaviour import SensoryLabeller
from cone_mj.world import sensors
from cone_mj.world.config import PHYSICS
from cone_mj.world.world import World
from tests.evaluate.test_warp_kernels import (
    B,
    commands_genomes,
    device_act,
    host_act,
    light_thresholds,
    pytestmark,  # noqa: F401  (gpu, and skipped without MuJoCo Warp)
    random_state,
    wp,  # noqa: F401  (the fixture)
)

NEAR = 1e-4  # a host quantity this close to its threshold: the float32 decision may differ (not compared)
FRONT_IR = np.abs(np.array(IR_ANGLES_DEG)) <= 45.0  # the heuristic's front sensors
SEEDS = np.arange(B, dtype=np.uint64) * np.uint64(7919) + np.uint64(11)  # device_act's prey noise seeds


def heuristic_loop(task, labeller=None):
    from cone_mj.evaluate.warp_epoch import DeviceLoop

    loop = DeviceLoop(World(task.world), task, BraitenbergPrey(), labeller, "cpu")
    loop.use(HeuristicPredator())
    return loop


def observe(world, qpos, sd):
    sim = types.SimpleNamespace(
        qpos=qpos.astype(np.float64), qvel=np.zeros((len(qpos), world.model.nv)), sensordata=sd.astype(float)
    )
    return world.observe(sim)


def state_of(h):
    """The host heuristic's state in the device's layout: wander, last x, last y, has_last."""
    return np.concatenate([h.wander[..., None], h.last, h.has_last[..., None]], axis=-1)


def near_thresholds(h, obs):
    """(B,) worlds where a host decision of this act sat within NEAR of its threshold (or an argmin/argmax
    tie, or the heading error at +-pi)."""
    pose, ir = obs.predator_pose, obs.predator_ir
    dist, _ = sensors.prey_geometry(pose, obs.prey_pose[..., :2])
    d = np.sort(dist, axis=-1)
    top = np.sort(ir, axis=-1)
    front = ir[..., FRONT_IR].max(axis=-1)
    to_last = h.last - pose[..., :2]
    desired = np.where(h.has_last, np.arctan2(to_last[..., 1], to_last[..., 0]), h.wander)
    err = sensors.wrap_angle(desired - pose[..., 2])
    near = (
        (np.abs(d[..., 0] - h.sensor_range) < NEAR)
        | (np.abs(np.hypot(*to_last.transpose(2, 0, 1)) - h.arrive) < NEAR)
        | (np.abs(front - h.wall_threshold) < NEAR)
        | (np.abs(np.abs(err) - np.pi) < 1e-3)
        | ((top[..., -1] - top[..., -2] < NEAR) & (top[..., -1] > 0))
    )
    if d.shape[-1] > 1:
        near |= d[..., 1] - d[..., 0] < NEAR
    return near.any(axis=1)


@pytest.mark.parametrize("physics", PHYSICS)
def test_heuristic_predators_match_the_host_over_iterations(wp, physics):  # noqa: F811
    task = get_task("pursuit", team_type=7, physics=physics, arena_side=1.0)  # 3 predators, 2 prey
    loop, rng = heuristic_loop(task), np.random.default_rng(3)
    world, npred = loop.world, task.n_predators
    h = HeuristicPredator()
    h.reset(SEEDS ^ PREY_SALT)  # the predators' noise seeds: the prey's ^ the salt
    state, clean = np.zeros((B, npred, 6)), np.ones(B, dtype=bool)
    seen = blocked = 0
    for t in range(12):
        qpos, sd = random_state(world, rng, spread=0.3)
        dev = device_act(wp, loop, qpos, sd, np.zeros((B, npred, 144)), state, t=t)
        obs = observe(world, qpos, sd)
        host = h.act(obs, t)
        clean &= ~near_thresholds(h, obs)
        state = dev["hidden"]
        np.testing.assert_allclose(dev["command"][clean, :npred], host[clean], atol=1e-5)
        want = state_of(h)[clean]
        got = state[clean, :, :4]
        np.testing.assert_array_equal(got[..., 3], want[..., 3])
        np.testing.assert_allclose(sensors.wrap_angle(got[..., 0] - want[..., 0]), 0, atol=1e-5)
        known = want[..., 3] > 0
        np.testing.assert_allclose(got[known][:, 1:3], want[known][:, 1:3], atol=1e-6)
        d = sensors.prey_geometry(obs.predator_pose, obs.prey_pose[..., :2])[0].min(axis=-1)
        seen += int((d < h.sensor_range)[clean].sum())
        front = obs.predator_ir[..., FRONT_IR].max(axis=-1)
        blocked += int(((front > h.wall_threshold) & (d >= h.sensor_range))[clean].sum())
    assert clean.sum() > B // 2 and seen > 50 and blocked > 50, (clean.sum(), seen, blocked)


def test_heuristic_decisions_either_side_of_their_thresholds_match_the_host(wp):  # noqa: F811
    """Predator 0 of each world at t = 5 from a set state: prey at the sensor range -+e, the last known
    position at the arrival distance -+e, the front IR at the wall threshold +-e (prey unseen and seen), the
    heading error at pi -+e."""
    task = get_task("pursuit", team_type=2, physics="planar", arena_side=1.0)  # 3 predators, 1 prey
    loop, h, e = heuristic_loop(task), HeuristicPredator(), 1e-3
    world, r, gap = loop.world, h.sensor_range, 2 * 0.0275
    # per case: prey x (predator 0 at the origin, heading 0), has_last, last (x, y), wander, front IR value
    cases = [
        (gap + r - e, 0, (0, 0), 0.5, 0),  # seen
        (gap + r + e, 0, (0, 0), 0.5, 0),  # unseen: wander
        (0.9, 1, (h.arrive - e, 0.0), 0.5, 0),  # reached: wander
        (0.9, 1, (0.0, h.arrive + e), 0.5, 0),  # not reached: to the last position
        (0.9, 0, (0, 0), 0.5, h.wall_threshold + e),  # blocked: a fresh heading from the noise
        (0.9, 0, (0, 0), 0.5, h.wall_threshold - e),  # not blocked
        (gap + 0.1, 0, (0, 0), 0.5, 0.9),  # blocked but the prey seen: to the prey
        (0.9, 0, (0, 0), np.pi - e, 0),  # heading error just below pi: turn left
        (0.9, 0, (0, 0), -np.pi + e, 0),  # just above -pi: turn right
    ]
    n, t = len(cases), 5
    poses = np.zeros((n, 4, 3))
    poses[:, 1:3, 0], poses[:, 1:3, 1] = -0.6, [[0.6, -0.6]]  # the others: far from predator 0 and the prey
    poses[:, 3, 0] = [c[0] for c in cases]
    qpos = np.tile(world.model.qpos0, (n, 1))
    world._pose.write(qpos, poses)
    sd = np.full((n, world.model.nsensordata), -1.0)
    sd[:, world.layout.ir_adr[0, 2]] = [r * (1 - c[4]) if c[4] else -1.0 for c in cases]  # ir_2, at 10 deg
    state = np.zeros((n, 3, 6))
    state[:, 0, 0] = [c[3] for c in cases]
    state[:, 0, 1:3] = [c[2] for c in cases]
    state[:, 0, 3] = [c[1] for c in cases]
    dev = device_act(
        wp, loop, qpos.astype(np.float32), sd.astype(np.float32), np.zeros((n, 3, 144)), state, t
    )
    h.reset(SEEDS[:n] ^ PREY_SALT)
    h.wander, h.last, h.has_last = state[..., 0].copy(), state[..., 1:3].copy(), state[..., 3] > 0
    host = h.act(observe(world, qpos, sd), t)
    np.testing.assert_allclose(dev["command"][:, :3], host, atol=1e-5)
    np.testing.assert_array_equal(dev["hidden"][:, :, 3], h.has_last)
    np.testing.assert_allclose(sensors.wrap_angle(dev["hidden"][:, :, 0] - h.wander), 0, atol=1e-5)
    cmd = host[:, 0]
    assert not np.allclose(cmd[0], cmd[1]) and not np.allclose(cmd[2], cmd[3]), cmd  # each pair differs
    assert not np.allclose(cmd[4], cmd[5]) and not np.allclose(cmd[7], cmd[8]), cmd
    assert h.wander[4, 0] != 0.5 and h.wander[6, 0] == 0.5  # blocked: a fresh heading; seen: none


@pytest.mark.parametrize("physics", PHYSICS)
def test_batched_prey_nets_match_the_host_world_by_world(wp, physics):  # noqa: F811
    from cone_mj.evaluate.warp_kernels.policy_args import pack_prey

    task = get_task("pursuit", team_type=7, physics=physics, arena_side=1.0)
    rng = np.random.default_rng(8)
    prey = PreyNet(rng.uniform(-3, 3, (B, 5, 8)), rng.uniform(-3, 3, (B, 2, 5)))
    from cone_mj.evaluate.warp_epoch import DeviceLoop

    loop = DeviceLoop(World(task.world), task, prey, None, "cpu")
    qpos, sd = random_state(loop.world, rng)
    loop.buffers(B).prey_weights.assign(pack_prey(prey))
    genomes, hidden = rng.uniform(-2, 2, (B, 3, 144)), np.zeros((B, 3, 6))
    dev = device_act(wp, loop, qpos, sd, genomes, hidden)
    host = host_act(loop.world, qpos, sd, genomes, hidden, prey)
    np.testing.assert_allclose(dev["command"][:, 3:], host["prey"], atol=1e-5)
    first = PreyNet(prey.w_hidden[0], prey.w_out[0]).act(host["obs"], 3)  # every world on net 0: not this
    assert np.abs(first - host["prey"]).max(axis=(1, 2))[1:].min() > 1e-3


def test_sensory_labels_of_random_states_match_the_host(wp):  # noqa: F811
    from cone_mj.evaluate.warp_epoch import DeviceLoop

    task = get_task("pursuit", team_type=7, physics="planar", arena_side=1.0)
    loop = DeviceLoop(World(task.world), task, BraitenbergPrey(), "sensory", "cpu")
    rng = np.random.default_rng(4)
    qpos, sd = random_state(loop.world, rng, spread=0.25)
    genomes, hidden = rng.uniform(-2, 2, (B, 3, 144)), rng.uniform(0, 1, (B, 3, 6))
    dev = device_act(wp, loop, qpos, sd, genomes, hidden)
    host = host_act(loop.world, qpos, sd, genomes, hidden, BraitenbergPrey())
    obs, cmd = host["obs"], host["pred"]
    want = SensoryLabeller().classify(cmd, obs.light)
    top = np.sort(obs.light, axis=-1)
    edge = light_thresholds(obs, loop.world.cfg.light_aperture).any(-1)  # sensed or not, which sensor
    edge |= (top[..., -1] - top[..., -2] < NEAR) & (top[..., -1] > 0)  # the strongest sensor a near tie
    edge |= np.abs(np.abs(cmd[..., 0] - cmd[..., 1]) - 1.0) < NEAR  # orbit's turn
    edge |= (np.abs(np.abs(cmd) - 0.1) < NEAR).any(-1)  # idle
    ok = ~edge
    got = dev["counts"].argmax(axis=-1)
    assert np.array_equal(got[ok], want[ok]) and ok.mean() > 0.8
    assert set(want[ok]) >= {1, 2, 3, 4}, np.unique(want[ok])


def test_sensory_labels_either_side_of_their_thresholds_match_the_host(wp):  # noqa: F811
    """Commands idle -+e, |left - right| at turn +-e, a prey sensed ahead, aside or not at all."""
    task = get_task("pursuit", team_type=2, physics="planar", arena_side=1.0)
    from cone_mj.evaluate.warp_epoch import DeviceLoop

    loop, e = DeviceLoop(World(task.world), task, BraitenbergPrey(), "sensory", "cpu"), 1e-3
    world = loop.world
    pairs = [(0.1 - e, -0.1 + e), (0.1 + e, 0.0), (0.5 + e, -0.5), (0.5 - e, -0.5), (0.6, 0.6), (0.3, 0.9)]
    bearings = [0.0, np.pi / 2, None]  # the prey 0.1 m ahead, to the left, out of range
    cmd = np.array([p for p in pairs for _ in bearings])[:, None].repeat(3, axis=1)
    n = len(cmd)
    poses = np.zeros((n, 4, 3))
    poses[:, 1:3, 0] = -0.6
    at = np.array([bearings[i % len(bearings)] for i in range(n)], dtype=object)
    poses[:, 3, :2] = [(0.9, 0.0) if a is None else (0.16 * np.cos(a), 0.16 * np.sin(a)) for a in at]
    qpos = np.tile(world.model.qpos0, (n, 1))
    world._pose.write(qpos, poses)
    sd = np.full((n, world.model.nsensordata), -1.0)
    hidden = np.zeros((n, 3, 6))
    dev = device_act(wp, loop, qpos.astype(np.float32), sd.astype(np.float32), commands_genomes(cmd), hidden)
    want = SensoryLabeller().classify(cmd, observe(world, qpos, sd).light)
    np.testing.assert_array_equal(dev["counts"].argmax(axis=-1), want)
    assert set(want[:, 0]) == {0, 1, 2, 3, 4}, want[:, 0]
