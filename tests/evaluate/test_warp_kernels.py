"""The device loop's kernels (cone_mj/evaluate/warp_kernels) against the host code eval=local runs, on the
same inputs: random states and the edge cases. float32 kernels, float64 host: equal within 1e-5, decisions
equal away from their thresholds. Marker gpu: Warp's CPU device (CONE_MJ_WARP_TESTS=1)."""

import importlib.util
import types

import numpy as np
import pytest

from cone_mj.control import PredatorNet
from cone_mj.control.braitenberg import BraitenbergPrey
from cone_mj.control.nets import PreyNet
from cone_mj.tasks import get_task
from cone_mj.tasks.behaviour import MotorLabeller
from cone_mj.tasks.fitness import Scorer
from cone_mj.world import capture, sensors
from cone_mj.world.config import PHYSICS
from cone_mj.world.world import World

pytestmark = [
    pytest.mark.gpu,
    pytest.mark.skipif(importlib.util.find_spec("mujoco_warp") is None, reason="MuJoCo Warp not installed"),
]
B = 64  # worlds of random states per test


@pytest.fixture(scope="module")
def wp():
    from cone_mj.evaluate.warp_import import import_warp

    return import_warp()[0]


def loop_for(task, prey):
    from cone_mj.evaluate.warp_epoch import DeviceLoop

    return DeviceLoop(World(task.world), task, prey, None, "cpu")


def random_state(world, rng, n=B, spread=0.35, tilt=0.05):
    """qpos and sensordata of n worlds: robots within `spread` m of each other, IR distances hit, missed and
    at the range's edge, shell distances either side of 0."""
    qpos = np.tile(world.model.qpos0, (n, 1))
    R = world.cfg.n_robots
    poses = np.concatenate(
        [rng.uniform(-spread, spread, (n, R, 2)), rng.uniform(-12, 12, (n, R, 1))], axis=-1
    )
    world._pose.write(qpos, poses)
    if world.cfg.physics == "wheels":  # tilted robots: the heading comes from the whole quaternion
        q = world._pose._quat
        qpos[:, q[:, 1:3]] += rng.uniform(-tilt, tilt, (n, R, 2))
        qpos[:, q] /= np.linalg.norm(qpos[:, q], axis=-1, keepdims=True)
    sd = np.zeros((n, world.model.nsensordata))
    rng_m, lay = world.cfg.sensor_range, world.layout
    ir = rng.uniform(0, 1.4 * rng_m, lay.ir_adr.shape[:1] + (n,) + lay.ir_adr.shape[1:])
    ir = np.moveaxis(ir, 0, 1)
    pick = rng.uniform(size=ir.shape)
    ir[pick < 0.2] = -1.0
    ir[(pick >= 0.2) & (pick < 0.25)] = rng_m  # exactly at the range
    sd[:, lay.ir_adr] = ir
    sd[:, lay.contact_adr] = rng.choice([-0.002, -1e-4, 0.003, 0.05], size=(n,) + lay.contact_adr.shape)
    return qpos.astype(np.float32), sd.astype(np.float32)


def device_act(wp, loop, qpos, sd, genomes, hidden, t=3, done=None):
    """One launch of the act kernel on these inputs: (ir, light, commands, ctrl, hidden, counts) as numpy."""
    bufs = loop.buffers(len(qpos))
    bufs.genomes.assign(genomes.astype(np.float32))
    bufs.hidden.assign(hidden.astype(np.float32))
    bufs.clock.assign(np.array([t], np.int32))
    bufs.done.assign(np.zeros(len(qpos), np.int32) if done is None else done.astype(np.int32))
    bufs.prey_seeds.assign(np.arange(len(qpos), dtype=np.uint64) * np.uint64(7919) + np.uint64(11))
    for name in ("counts", "switches", "possible"):
        bufs.arrays[name].zero_()
    bufs.prev.fill_(-1)
    ctrl = wp.zeros((len(qpos), loop.world.model.nu), dtype=wp.float32)
    loop.act(wp.array(qpos), wp.array(sd), ctrl, bufs)
    return {k: bufs.arrays[k].numpy().copy() for k in ("ir", "light", "command", "hidden", "counts")} | {
        "ctrl": ctrl.numpy()
    }


def host_act(world, qpos, sd, genomes, hidden, prey, t=3):
    """The same iteration on the host: World.observe, PredatorNet.act, the prey's act, World.command, the
    labels."""
    sim = types.SimpleNamespace(
        qpos=qpos.astype(np.float64),
        qvel=np.zeros((len(qpos), world.model.nv)),
        sensordata=sd.astype(np.float64),
        ctrl=np.zeros((len(qpos), world.model.nu)),
    )
    obs = world.observe(sim)
    net = PredatorNet(genomes)
    net.hidden = hidden.copy()
    prey.reset(np.arange(len(qpos), dtype=np.uint64) * np.uint64(7919) + np.uint64(11))
    pred_cmd, prey_cmd = net.act(obs, t), prey.act(obs, t)
    world.command(sim, np.concatenate([pred_cmd, prey_cmd], axis=1))
    return {
        "ir": obs.ir,
        "light": obs.light,
        "pred": pred_cmd,
        "prey": prey_cmd,
        "hidden": net.hidden,
        "ctrl": sim.ctrl,
        "labels": MotorLabeller().classify(pred_cmd),
        "obs": obs,
    }


def light_thresholds(obs, aperture):
    """(B, n, N_LIGHT) True where a prey sits within 1e-4 rad of a light sensor's aperture edge."""
    _, bearing = sensors.prey_geometry(obs.predator_pose, obs.prey_pose[..., :2])
    off = sensors.wrap_angle(bearing[..., None] - sensors.LIGHT_ANGLES)
    return (np.abs(np.abs(off) - aperture / 2) < 1e-4).any(axis=2)


@pytest.mark.parametrize("physics", PHYSICS)
@pytest.mark.parametrize("prey_kind", ["net", "braitenberg"])
def test_readings_controllers_prey_commands_and_labels_match_the_host(wp, physics, prey_kind):
    task = get_task("pursuit", team_type=7, physics=physics, arena_side=1.0)  # 3 predators, 2 prey
    rng = np.random.default_rng(5)
    prey = (
        PreyNet(rng.uniform(-3, 3, (5, 8)), rng.uniform(-3, 3, (2, 5)))
        if prey_kind == "net"
        else BraitenbergPrey()
    )
    loop = loop_for(task, prey)
    world = loop.world
    qpos, sd = random_state(world, rng)
    genomes = rng.uniform(-2, 2, (B, task.n_predators, 144))
    hidden = rng.uniform(0, 1, (B, task.n_predators, 6))
    dev, host = (
        device_act(wp, loop, qpos, sd, genomes, hidden),
        host_act(world, qpos, sd, genomes, hidden, prey),
    )
    np.testing.assert_allclose(dev["ir"], host["ir"], atol=1e-6)
    assert (host["ir"] > 0).sum() > 500 and (host["light"] > 0).sum() > 100  # sensors see things
    edge = light_thresholds(host["obs"], world.cfg.light_aperture)
    np.testing.assert_allclose(dev["light"][~edge], host["light"][~edge], atol=1e-5)
    npred = task.n_predators
    np.testing.assert_allclose(dev["hidden"], host["hidden"], atol=1e-5)
    np.testing.assert_allclose(dev["command"][:, :npred], host["pred"], atol=1e-5)
    if prey_kind == "braitenberg":  # jammed prey turn on the spot by the noise stream's sign: both signs seen
        ir = host["obs"].prey_ir
        jam = np.minimum(ir[..., 2], ir[..., 3]) > 0.5
        assert jam.sum() > 3 and len(np.unique(np.round(host["prey"][jam][:, 0]))) == 2
    np.testing.assert_allclose(dev["command"][:, npred:], host["prey"], atol=1e-5)
    np.testing.assert_allclose(dev["ctrl"], host["ctrl"], rtol=1e-5, atol=1e-4)
    counts = np.eye(5, dtype=int)[host["labels"]]
    assert np.array_equal(dev["counts"], counts)


def commands_genomes(cmd):
    """Genomes whose nets output cmd (B, n, 2) from zero inputs: hidden 0.5 each, out = tanh(0.25 w)."""
    g = np.zeros(cmd.shape[:2] + (6, 24))
    g[..., 0, 22:24] = 4 * np.arctanh(cmd)
    return g.reshape(cmd.shape[:2] + (144,))


def test_labels_at_their_thresholds_match_the_host(wp):
    task = get_task("pursuit", team_type=2, physics="planar", arena_side=1.0)
    loop = loop_for(task, BraitenbergPrey())
    e = 1e-3  # either side of each rule's threshold (idle 0.1, arc 0.25 x v, spin |w| = |v|, reverse v = 0)
    pairs = [
        (0.1 - e, 0.1 - e),
        (0.1 + e, 0.0),
        (-0.1 + e, 0.1 - e),
        (0.5, 0.3),
        (0.625 + e, 0.375 - e),
        (0.625 - e, 0.375 + e),
        (0.5, 0.0 + e),
        (0.5, -e),
        (-0.5, -0.5),
        (-0.5, 0.4),
        (0.3, -0.3),
        (0.0, 0.0),
        (0.9, 0.9),
        (-0.2, 0.3),
    ]
    cmd = np.array(pairs)[:, None, :].repeat(3, axis=1)
    world = loop.world
    qpos = np.tile(world.model.qpos0, (len(cmd), 1)).astype(np.float32)
    world._pose.write(qpos, np.zeros((len(cmd), world.cfg.n_robots, 3)) + np.arange(4)[None, :, None])
    sd = np.full((len(cmd), world.model.nsensordata), -1.0, np.float32)  # nothing seen: zero inputs
    dev = device_act(wp, loop, qpos, sd, commands_genomes(cmd), np.zeros((len(cmd), 3, 6)))
    np.testing.assert_allclose(dev["command"][:, :3], cmd, atol=1e-6)
    want = MotorLabeller().classify(cmd)
    assert np.array_equal(dev["counts"].argmax(axis=-1), want), (
        dev["counts"].argmax(axis=-1)[:, 0],
        want[:, 0],
    )
    assert set(want[:, 0]) == {0, 1, 2, 3, 4}


def test_float32_controllers_stay_within_1e5_of_float64_over_300_iterations(wp):
    """The drift of the recurrent state: the device's float32 nets and the host's float64 ones fed the same
    readings for 300 iterations (the readings themselves from the same float32 states)."""
    task = get_task("pursuit", team_type=2, physics="planar", arena_side=1.0)
    loop = loop_for(task, BraitenbergPrey())
    rng = np.random.default_rng(9)
    genomes = rng.uniform(-1, 1, (B, 3, 144))
    net = PredatorNet(genomes)
    bufs = loop.buffers(B)
    worst = 0.0
    for t in range(300):
        qpos, sd = random_state(loop.world, rng)
        sim = types.SimpleNamespace(
            qpos=qpos.astype(np.float64),
            qvel=np.zeros((B, loop.world.model.nv)),
            sensordata=sd.astype(np.float64),
        )
        host = net.act(loop.world.observe(sim), t)
        if t == 0:
            bufs.genomes.assign(genomes.reshape(B, 3, 6, 24).astype(np.float32))
            bufs.hidden.zero_()
        bufs.clock.assign(np.array([t], np.int32))
        loop.act(wp.array(qpos), wp.array(sd), wp.zeros((B, loop.world.model.nu), dtype=wp.float32), bufs)
        worst = max(worst, float(np.abs(bufs.command.numpy()[:, :3] - host).max()))
    print(f"float32 vs float64 predator commands over 300 iterations: max difference {worst:.1e}")
    assert worst < 1e-5, worst


def score_case(wp, task, rng, t, n=B):
    """One launch of the score kernel and the host's capture rule and Scorer.update on the same random worlds:
    prey that moved about eps, touched by 0 to all predators, predators at the sensor range's edge."""
    loop = loop_for(task, BraitenbergPrey())
    world, npred = loop.world, task.n_predators
    qpos, sd = random_state(world, rng, n=n, spread=0.25)
    end = world.xy(types.SimpleNamespace(qpos=qpos.astype(np.float64)))
    step = rng.uniform(0, 2, (n, world.cfg.n_robots, 1)) * max(task.capture_eps, task.idle_eps)
    step[1, npred:] = 0.0  # world 1: its prey held still, and (below) touched by every predator
    angle = rng.uniform(-np.pi, np.pi, step.shape)
    start = end - step * np.concatenate([np.cos(angle), np.sin(angle)], axis=-1)
    sd[1, world.layout.contact_adr] = -0.001
    # world 0: predator 0 at the sensor range's edge from the prey (its closeness 0 or 1e-7)
    prey0 = end[0, npred]
    far = prey0 + [2 * 0.0275 + world.cfg.sensor_range, 0.0]
    qpos[0, world.layout.qpos_adr[0] : world.layout.qpos_adr[0] + 2] = far
    end[0, 0] = far
    done = (rng.uniform(size=n) < 0.2).astype(np.int32)
    bufs = loop.buffers(n)
    for name, v in (("start_xy", start), ("clock", np.array([t])), ("done", done)):
        bufs.arrays[name].assign(np.asarray(v, dtype=np.float32 if name == "start_xy" else np.int32))
    for name in ("capture", "approach", "idle_count", "steps"):
        bufs.arrays[name].zero_()
    bufs.capture_time.fill_(-1)
    loop.score(wp.array(qpos), wp.array(sd), bufs)
    scorer = Scorer(task, n)
    scorer.done[:] = done.astype(bool)
    sim = types.SimpleNamespace(qpos=qpos.astype(np.float64), sensordata=sd.astype(np.float64))
    end64 = world.xy(sim)
    moved = np.hypot(*(end64 - start.astype(np.float32)).transpose(2, 0, 1))
    touching = world.touching(sim)
    caught = capture.captured(task.rule, task.k, touching, moved[:, npred:], task.capture_eps)
    prox = sensors.prey_proximity(end64[:, :npred], end64[:, npred:], world.cfg.sensor_range)
    scorer.update(t, caught, moved, prox if task.approach_weight > 0 else None)
    dev = {
        k: bufs.arrays[k].numpy()
        for k in ("capture", "approach", "idle_count", "done", "capture_time", "steps")
    }
    near = (np.abs(moved - task.capture_eps) < 1e-6).any(axis=1) | (np.abs(moved - task.idle_eps) < 1e-6).any(
        axis=1
    )
    return dev, scorer, caught, done, near


SCORE_TASKS = {
    "pursuit immobilized, approach kth": dict(name="pursuit", team_type=7, approach_weight=0.3),
    "pursuit, approach closest_k, idle": dict(
        name="pursuit", team_type=4, approach_weight=0.5, approach_rule="closest_k", idle_exclusion=True
    ),
    "validation 1 collision, end on capture": dict(name="validation", task_id=1),
    "validation 2 contact_k, end on capture": dict(name="validation", task_id=2, idle_exclusion=True),
    "validation 3 immobilized by 3": dict(name="validation", task_id=3, approach_weight=0.2),
}


@pytest.mark.parametrize("case", list(SCORE_TASKS))
@pytest.mark.parametrize("t", [0, 299])
def test_captures_fitness_idle_and_done_match_the_host(wp, case, t):
    opts = dict(SCORE_TASKS[case])
    task = get_task(opts.pop("name"), physics="planar", arena_side=1.0, iterations=300, **opts)
    dev, host, caught, done, near = score_case(wp, task, np.random.default_rng(t + len(case)), t)
    ok = ~near
    assert caught[ok & (done == 0)].any() and (~caught[ok]).any()  # both decisions occur
    np.testing.assert_allclose(dev["capture"][ok], host.capture[ok], atol=0)
    np.testing.assert_allclose(dev["approach"][ok], host.approach[ok], atol=1e-5)
    np.testing.assert_array_equal(dev["idle_count"][ok], host.idle[ok])
    np.testing.assert_array_equal(dev["done"][ok].astype(bool), host.done[ok])
    np.testing.assert_array_equal(dev["capture_time"][ok], host.capture_time[ok])
    np.testing.assert_array_equal(dev["steps"], 1 - done)
