"""SPEC §11's agreement checks of eval=warp's physics against C MuJoCo, state by state on any Warp device
(tests and benchmarks/warp_agreement.py).

float32 physics cannot be bit-identical to the CPU, so each check measures a
difference: trajectories under fixed commands in open space, the sensing
pass at the same states, and the contacts and captures of scripted scenes.
"""

from __future__ import annotations

import numpy as np

from cone_mj.control import HeuristicPredator
from cone_mj.control.prey import make_prey
from cone_mj.core.seeds import epoch_streams, prey_noise_seeds
from cone_mj.evaluate.warp_sim import WarpSim
from cone_mj.tasks import get_task
from cone_mj.world import iteration, sensors
from cone_mj.world.builder import CONTACT_CUTOFF
from cone_mj.world.config import WorldConfig
from cone_mj.world.sim import BatchSim
from cone_mj.world.world import World

SETTLE_ITERATIONS = 5  # wheels: iterations at rest before the fixed commands (see trajectory_error)
NEAR_RANGE = 1e-4  # m: a rangefinder distance this close to the sensor range is a threshold case
NEAR_CONTACT = 1e-5  # m: a shell distance this close to 0 is a threshold case


def _copy_state(src, dst) -> None:
    """dst (a WarpSim) at src's state: qpos and qvel, then the sensing pass."""
    dst.reset()
    dst.qpos[:] = src.qpos
    dst.qvel[:] = src.qvel
    dst.sense()


def trajectory_error(
    physics: str,
    *,
    n_worlds: int = 4,
    iterations: int = 50,
    settle: bool = True,
    device: str = "cpu",
    seed: int = 1,
) -> dict:
    """Max distance (m) between C MuJoCo's and Warp's robot positions under fixed random commands in a 10 m
    arena.

    Each robot holds one wheel command pair in [-1, 1] (circles, apart from walls
    and each other). settle (wheels): start from the state C MuJoCo reaches
    after SETTLE_ITERATIONS at rest, copied into Warp. From the placement itself
    every wheel and caster sits exactly on the floor (distance 0, the contact
    threshold), and float32 rounding makes some of them contacts that C
    MuJoCo leaves out, so the first step already differs by millimetres.
    """
    world = World(WorldConfig(physics=physics, n_predators=3, arena_side=10.0))
    starts = np.stack([world.sample_starts(epoch_streams(seed, e)[0]) for e in range(n_worlds)])
    cmd = np.random.default_rng(seed).uniform(-1, 1, size=(n_worlds, world.cfg.n_robots, 2))
    c = BatchSim(world.model, n_worlds)
    g = WarpSim(world.model, n_worlds, n_robots=world.cfg.n_robots, device=device)
    world.place(c, starts)
    if settle and physics == "wheels":
        for _ in range(SETTLE_ITERATIONS):
            c.step(world.cfg.n_substeps)
        c.sense()
    _copy_state(c, g)
    npred, err, heading, ir_flips, touches = world.cfg.n_predators, [], [], 0, 0
    for _ in range(iterations):
        infos = []
        for sim in (c, g):
            start = iteration.begin(world, sim, cmd[:, :npred], cmd[:, npred:])
            sim.step(world.cfg.n_substeps)
            infos.append(iteration.finish(world, sim, start, "immobilized", 2, 0.001))
        pc, pg = world.poses(c), world.poses(g)
        err.append(np.hypot(*(pc[..., :2] - pg[..., :2]).transpose(2, 0, 1)).max())
        heading.append(np.abs(sensors.wrap_angle(pc[..., 2] - pg[..., 2])).max())
        ir_c = world.observe(c).ir
        ir_flips += int(((ir_c > 0) != (world.observe(g).ir > 0)).sum())
        touches += int(infos[0].touching.sum() + infos[1].touching.sum())
    err = np.array(err)
    return {
        "physics": physics,
        "settled": bool(settle and physics == "wheels"),
        "worlds": n_worlds,
        "iterations": iterations,
        "max_error_m": float(err.max()),
        "error_m_by_iteration": err.tolist(),
        "max_heading_error_rad": float(max(heading)),
        "ir_decision_flips": ir_flips,
        "touches": touches,
    }


def sensing_agreement(
    physics: str,
    *,
    n_worlds: int = 4,
    iterations: int = 40,
    arena_side: float = 0.7,
    device: str = "cpu",
    seed: int = 2,
) -> dict:
    """The sensing pass on Warp at C MuJoCo's own states (a heuristic chase in a small arena: walls and
    contacts).

    Every iteration C MuJoCo's qpos is copied into Warp and both sense; IR
    readings, seen / not seen, and predator-prey contact decisions are
    compared, apart from threshold cases (a distance within NEAR_RANGE of the
    sensor range, a shell distance within NEAR_CONTACT of 0).
    """
    task = get_task("pursuit", team_type=2, physics=physics, arena_side=arena_side, iterations=iterations)
    world = World(task.world)
    streams = [epoch_streams(seed, e) for e in range(n_worlds)]
    starts = np.stack([world.sample_starts(rng) for rng, _ in streams])
    noise = np.array([n for _, n in streams], dtype=np.uint64)
    c = BatchSim(world.model, n_worlds)
    g = WarpSim(world.model, n_worlds, n_robots=world.cfg.n_robots, device=device)
    world.place(c, starts)
    pred, prey = HeuristicPredator(), make_prey(None)
    pred.reset(noise)
    prey.reset(prey_noise_seeds(noise))
    lay, rng_m = world.layout, world.cfg.sensor_range
    out = {
        "readings": 0,
        "ir_hits": 0,
        "contacts": 0,
        "ir_max_diff": 0.0,
        "ir_decision_flips": 0,
        "ir_threshold_cases": 0,
        "contact_distance_max_diff_m": 0.0,
        "contact_decision_flips": 0,
        "contact_threshold_cases": 0,
    }
    for t in range(iterations):
        obs = world.observe(c)
        start = iteration.begin(world, c, pred.act(obs, t), prey.act(obs, t))
        c.step(world.cfg.n_substeps)
        iteration.finish(world, c, start, task.rule, task.k, task.capture_eps)
        _copy_state(c, g)
        dc, dg = c.sensordata[:, lay.ir_adr], g.sensordata[:, lay.ir_adr]
        rc, rg = sensors.ir_readings(dc, rng_m), sensors.ir_readings(dg, rng_m)
        edge = np.abs(dc - rng_m) < NEAR_RANGE
        out["readings"] += dc.size
        out["ir_hits"] += int((rc > 0).sum())
        out["ir_max_diff"] = max(out["ir_max_diff"], float(np.abs(rc - rg).max()))
        out["ir_decision_flips"] += int(((rc > 0) != (rg > 0))[~edge].sum())
        out["ir_threshold_cases"] += int(edge.sum())
        sc, sg = c.sensordata[:, lay.contact_adr], g.sensordata[:, lay.contact_adr]
        near = np.abs(sc) < NEAR_CONTACT
        both = (sc < CONTACT_CUTOFF) & (sg < CONTACT_CUTOFF)
        if both.any():
            out["contact_distance_max_diff_m"] = max(
                out["contact_distance_max_diff_m"], float(np.abs(sc - sg)[both].max())
            )
        out["contacts"] += int((sc < 0).sum())
        out["contact_decision_flips"] += int(((sc < 0) != (sg < 0))[~near].sum())
        out["contact_threshold_cases"] += int(near.sum())
    return {"physics": physics, "worlds": n_worlds, "iterations": iterations, "arena_side": arena_side, **out}


R = 0.0275  # robot radius (m)
# Scripted scenes (2 predators, 1 prey, 1 m arena): poses (x, y, heading) and wheel commands per robot
SCENES = {
    "pinned to a wall by two": (
        [(0.5 - 3 * R - 0.005, 0.03, 0.0), (0.5 - 3 * R - 0.005, -0.03, 0.0), (0.5 - R - 0.001, 0.0, 0.0)],
        [[1, 1], [1, 1], [0, 0]],
    ),
    "pushed by one in the open": (
        [(-0.2, 0.0, 0.0), (-0.3, 0.4, 0.0), (-0.2 + 2 * R + 0.002, 0.0, 0.0)],
        [[1, 1], [0, 0], [0, 0]],
    ),
    "squeezed from both sides": (
        [(-2 * R - 0.003, 0.0, 0.0), (2 * R + 0.003, 0.0, np.pi), (0.0, 0.0, np.pi / 2)],
        [[1, 1], [1, 1], [0, 0]],
    ),
    "free, far from both": (
        [(-0.3, -0.3, 0.0), (0.3, -0.3, 0.0), (0.3, 0.3, 0.0)],
        [[0.5, 0.5], [0, 0], [0, 0]],
    ),
}


def scripted_captures(physics: str, *, iterations: int = 20, device: str = "cpu") -> dict:
    """Contacts and immobilized-capture decisions of scripted scenes, iteration by iteration, on both engines.

    A decision counts as a threshold case when the prey's displacement is
    within 1e-5 m of the capture rule's eps.
    """
    task = get_task("validation", task_id=3, arena_side=1.0, physics=physics)
    world = World(WorldConfig(n_predators=2, n_prey=1, arena_side=1.0, physics=physics))
    poses = np.array([p for p, _ in SCENES.values()], dtype=float)
    cmd = np.array([c for _, c in SCENES.values()], dtype=float)
    n = len(SCENES)
    c = BatchSim(world.model, n)
    g = WarpSim(world.model, n, n_robots=world.cfg.n_robots, device=device)
    out = {
        "physics": physics,
        "scenes": list(SCENES),
        "iterations": iterations,
        "touches": 0,
        "captures": 0,
        "touch_flips": 0,
        "capture_flips": 0,
        "threshold_cases": 0,
        "captured_iterations": {},
    }
    for sim in (c, g):
        world.place(sim, poses)
    caught = np.zeros((2, n), dtype=int)
    for _ in range(iterations):
        infos = []
        for sim in (c, g):
            start = iteration.begin(world, sim, cmd[:, :2], cmd[:, 2:])
            sim.step(world.cfg.n_substeps)
            infos.append(iteration.finish(world, sim, start, "immobilized", 2, task.capture_eps))
        a, b = infos
        edge = np.abs(a.moved[:, 2] - task.capture_eps) < 1e-5
        out["touches"] += int(a.touching.sum())
        out["captures"] += int(a.captured.sum())
        out["touch_flips"] += int((a.touching != b.touching).sum())
        out["capture_flips"] += int((a.captured != b.captured)[~edge].sum())
        out["threshold_cases"] += int(edge.sum())
        caught += np.stack([a.captured[:, 0], b.captured[:, 0]])
    out["captured_iterations"] = {
        name: [int(caught[0, i]), int(caught[1, i])] for i, name in enumerate(SCENES)
    }
    return out
