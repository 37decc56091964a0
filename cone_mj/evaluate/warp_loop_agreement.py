"""SPEC §11's checks of eval=warp's device loop (warp_epoch) against eval=local and the host loop (eval=warp
before the device loop), on any Warp device: trajectories, capture statistics of a trained team and of the
heuristic predators, random teams' fitness ranks. The host code is the reference; the device runs float32
controllers on float32 physics."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cone_mj.control import HeuristicPredator, PredatorNet
from cone_mj.control.prey import make_prey
from cone_mj.core.layout import CONTROLLER_GENES
from cone_mj.core.seeds import epoch_streams, prey_noise_seeds
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.evaluate.warp_epoch import DeviceLoop, pack_genomes
from cone_mj.evaluate.warp_evaluation_agreement import lab_task, random_teams, spearman
from cone_mj.evaluate.warp_evaluator import WarpEvaluator
from cone_mj.evaluate.warp_physics_agreement import SETTLE_ITERATIONS, _copy_state
from cone_mj.evaluate.warp_sim import WarpSim
from cone_mj.tasks import get_task
from cone_mj.world import iteration
from cone_mj.world.sim import BatchSim
from cone_mj.world.world import World

# A CONE team of lab (planar, team type 2, 0.8 m, 300 iterations, approach 0.3) after 150 generations: it
# captures
TRAINED_TEAM = "docs/results/regime/runs/h3-lab150/cone_team2_seed0/best_team.npz"
CAPTURE_MARGIN = 0.15  # SPEC §11: capture statistics within 15 %


def relative_difference_interval(a, b, level: float = 0.95) -> list[float]:
    """The 95 % paired bootstrap interval (BCa, over epochs: both engines ran the same starts) of
    (mean(a) - mean(b)) / mean(b)."""
    from scipy.stats import bootstrap

    def rel(x, y, axis=-1):
        return (x.mean(axis=axis) - y.mean(axis=axis)) / y.mean(axis=axis)

    data = (np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    ci = bootstrap(data, rel, paired=True, vectorized=True, confidence_level=level, rng=0).confidence_interval
    return [float(ci.low), float(ci.high)]


def within_margin(interval, margin: float = CAPTURE_MARGIN) -> str:
    """ "within" when the whole interval lies inside +-margin, "outside" when none of it does, else
    "undecided" (more epochs would tell)."""
    low, high = interval
    if -margin <= low and high <= margin:
        return "within"
    return "outside" if low > margin or high < -margin else "undecided"


def _host_iteration(world, task, sim, nets, prey, t) -> None:
    obs = world.observe(sim)
    start = iteration.begin(world, sim, nets.act(obs, t), prey.act(obs, t))
    sim.step(world.cfg.n_substeps)
    iteration.finish(world, sim, start, task.rule, task.k, task.capture_eps)


def loop_trajectory_error(
    physics: str, *, n_worlds: int = 8, iterations: int = 50, device: str = "cpu", seed: int = 1
) -> dict:
    """Max distance (m) between robot positions of the device loop, C MuJoCo and the host loop on Warp, driven
    by the same random nets and prey in a 10 m arena (open space), from the same state.

    Wheels start from C MuJoCo's state after SETTLE_ITERATIONS at rest (the placement is an exact contact
    threshold: warp_physics_agreement.trajectory_error), copied into both Warp batches.
    """
    task = get_task("pursuit", team_type=2, physics=physics, arena_side=10.0, iterations=iterations)
    world, n = World(task.world), n_worlds
    genomes = np.random.default_rng(seed).uniform(-1, 1, (n, task.n_predators, CONTROLLER_GENES))
    streams = [epoch_streams(seed, e) for e in range(n)]
    starts = np.stack([world.sample_starts(rng) for rng, _ in streams])
    noise = np.array([s for _, s in streams], dtype=np.uint64)
    c = BatchSim(world.model, n)
    world.place(c, starts)
    if physics == "wheels":
        for _ in range(SETTLE_ITERATIONS):
            c.step(world.cfg.n_substeps)
        c.sense()
    h = WarpSim(world.model, n, n_robots=world.cfg.n_robots, device=device)
    _copy_state(c, h)
    g = WarpSim(world.model, n, n_robots=world.cfg.n_robots, device=device)
    prey = make_prey(None)
    loop = DeviceLoop(world, task, prey, None, device)
    bufs = loop.buffers(n)
    loop.start(g, bufs, pack_genomes(PredatorNet(genomes)), starts, prey_noise_seeds(noise))
    g._d.qpos.assign(c.qpos.astype(np.float32))
    g._d.qvel.assign(c.qvel.astype(np.float32))
    g.device_sense()
    host = []
    for sim in (c, h):
        nets, p = PredatorNet(genomes), make_prey(None)
        nets.reset(noise)
        p.reset(prey_noise_seeds(noise))
        host.append((sim, nets, p))
    err = {"device_vs_c": [], "device_vs_host_loop": [], "host_loop_vs_c": []}
    touches = 0
    for t in range(iterations):
        for sim, nets, p in host:
            _host_iteration(world, task, sim, nets, p, t)
        loop.iteration(g, bufs)
        g.qpos[:] = g._d.qpos.numpy()  # test only: a copy per iteration to compare trajectories
        xy = [world.xy(s) for s in (c, h, g)]
        for key, (a, b) in zip(err, ((2, 0), (2, 1), (1, 0)), strict=True):
            err[key].append(float(np.hypot(*(xy[a] - xy[b]).transpose(2, 0, 1)).max()))
        touches += int(world.touching(c).sum())
    return {
        "physics": physics,
        "worlds": n,
        "iterations": iterations,
        "touches": touches,
        **{f"max_error_m_{k}": max(v) for k, v in err.items()},
        "error_m_by_iteration": err,
    }


ENGINES = ("local", "host_loop", "device_loop")


def _engines(task, n_epochs: int, device: str, nworld: int | None, engines=ENGINES) -> dict:
    """eval=local, eval=warp's host loop (before issue 40) and its device loop, those named."""
    make = {
        "local": lambda: Evaluator(task, n_epochs=n_epochs),
        "host_loop": lambda: WarpEvaluator(
            task, n_epochs=n_epochs, device=device, nworld=nworld, loop="host"
        ),
        "device_loop": lambda: WarpEvaluator(task, n_epochs=n_epochs, device=device, nworld=nworld),
    }
    return {k: make[k]() for k in engines}


def trained_team() -> np.ndarray:
    """The trained team's genomes (3, 144), from the checkout's docs/results (FileNotFoundError outside
    one)."""
    with np.load(Path(__file__).resolve().parents[2] / TRAINED_TEAM) as f:
        return f["team"]


def _capture_scores(out: dict, task, predators, epochs: int, seed: int, device, nworld, engines) -> dict:
    """Each engine's capture score of `predators` over epochs 0..epochs-1 of `seed` into out: the scores,
    their mean, the share of epochs with a capture, and each pair's relative difference of the means."""
    seeds, eps = np.full(epochs, seed, dtype=np.uint64), np.arange(epochs)
    for name, ev in _engines(task, 1, device, nworld or epochs, engines).items():
        cap = ev.rollout(predators, seeds, eps).capture
        out[name] = cap.tolist()
        out[f"{name}_mean"] = float(cap.mean())
        out[f"{name}_epochs_with_capture"] = float((cap > 0).mean())
    return compare_engines(out, engines)


def compare_engines(out: dict, engines=ENGINES) -> dict:
    """Each pair of engines' capture scores in out (per epoch, the same epochs), compared: the relative
    difference of the means, its 95 % paired interval and its verdict against 15 %, for the score and for
    the share of epochs with a capture (`_share_`). Also rereads a saved benchmark's rows."""
    for a, b in (("host_loop", "local"), ("device_loop", "local"), ("device_loop", "host_loop")):
        if a not in engines or b not in engines:
            continue
        for tag, x, y in (
            ("", np.asarray(out[a], dtype=float), np.asarray(out[b], dtype=float)),
            ("_share", (np.asarray(out[a]) > 0).astype(float), (np.asarray(out[b]) > 0).astype(float)),
        ):
            base = y.mean()
            out[f"{a}_vs_{b}{tag}_relative_difference"] = (x.mean() - base) / base if base else float("nan")
            interval = relative_difference_interval(x, y) if base else [float("nan")] * 2
            out[f"{a}_vs_{b}{tag}_interval"] = interval
            out[f"{a}_vs_{b}{tag}_within_15"] = within_margin(interval)
    return out


def loop_capture_statistics(
    physics: str,
    *,
    epochs: int = 100,
    iterations: int = 300,
    seed: int = 0,
    device: str = "cpu",
    nworld: int | None = None,
    engines=ENGINES,
) -> dict:
    """The trained team's capture score per epoch (iterations with the prey immobilized) on eval=local, the
    host loop and the device loop: the same epochs (starts, noise) on all three, lab's task."""
    team = PredatorNet(np.repeat(trained_team()[None], epochs, axis=0))
    out = {"physics": physics, "epochs": epochs, "iterations": iterations, "team": TRAINED_TEAM}
    return _capture_scores(out, lab_task(physics, iterations), team, epochs, seed, device, nworld, engines)


def loop_heuristic_captures(
    team_type: int,
    physics: str,
    *,
    epochs: int = 100,
    iterations: int = 300,
    arena_side: float = 1.0,
    seed: int = 0,
    device: str = "cpu",
    nworld: int | None = None,
    engines=ENGINES,
) -> dict:
    """The heuristic predators' capture score per epoch on eval=local, the host loop and the device loop (its
    kernels since issue 40): the same epochs on all three, warp_evaluation_agreement.capture_statistics'
    task."""
    task = get_task(
        "pursuit", team_type=team_type, physics=physics, arena_side=arena_side, iterations=iterations
    )
    out = {"team_type": team_type, "physics": physics, "epochs": epochs, "iterations": iterations}
    return _capture_scores(out, task, HeuristicPredator(), epochs, seed, device, nworld, engines)


def loop_rank_agreement(
    physics: str,
    *,
    teams: int = 64,
    n_epochs: int = 2,
    iterations: int = 300,
    seed: int = 0,
    device: str = "cpu",
    nworld: int | None = None,
) -> dict:
    """Spearman of random teams' fitness (U[-1, 1], lab's task) between the device loop, eval=local and the
    host loop."""
    task = lab_task(physics, iterations)
    genomes, seeds = random_teams(task, teams, seed)
    fit = {
        k: ev.evaluate(genomes, seeds).team_fitness
        for k, ev in _engines(task, n_epochs, device, nworld).items()
    }
    return {
        "physics": physics,
        "teams": teams,
        "n_epochs": n_epochs,
        "iterations": iterations,
        "spearman_device_vs_local": spearman(fit["device_loop"], fit["local"]),
        "spearman_device_vs_host_loop": spearman(fit["device_loop"], fit["host_loop"]),
        "spearman_host_loop_vs_local": spearman(fit["host_loop"], fit["local"]),
        "max_fitness_difference_device_vs_local": float(np.abs(fit["device_loop"] - fit["local"]).max()),
        **{f"{k}_fitness": v.tolist() for k, v in fit.items()},
    }
