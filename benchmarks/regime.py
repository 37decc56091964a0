"""The regime of every protocol (SPEC §11): how much of a lifetime is search and how much is pursuit.

    python benchmarks/regime.py [--protocols lab paper] [--tasks pursuit:2 validation:3] [--tiny] [overrides
    ...]

Per protocol and task, in the protocol's own physics, arena, iterations, epochs, prey and fitness settings:
arena side / sensor range; the share of start positions (the world's own sampler) and of iterations
(random and heuristic teams) with a prey in sensor range of some predator; iterations to cross the arena at
the predators' measured top speed; the heuristic predators' distance per epoch / arena side; the heuristic
and random teams' capture score per epoch (iterations with a prey immobilized). "In sensor range" is the
light sensors' own rule: surface distance (centre distance - 2 robot radii) below 0.22 m, which the ring of 8
light sensors sees in every direction (cone_mj.world.sensors.light_readings). Teams live the held-out
lifetimes of run seed 0 (the first 10 are summary.json's `test`); random teams are drawn as
cone_mj.analysis.baselines draws them. A task whose robots do not fit the protocol's arena runs in the
smallest arena that does, rounded up to 0.05 m (the row says so). Extra overrides apply to every row.
Writes benchmarks/results/regime.json (--out) and prints a markdown table.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

OUT = Path(__file__).parent / "results" / "regime.json"
TASKS = ("pursuit:2", "validation:3", "pursuit:10")
START_SEED = 20_12  # the start-position draws' stream
CROSS_SIDE = 20.0  # m: the top-speed drive runs with the walls this far apart, so nothing is hit
CROSS_ITERATIONS, CROSS_FROM, CROSS_SIMS = 30, 10, 16  # top speed: median step over iterations 10-29
BATCH_SIMS = 40  # epochs per traced batch (bounds the trace's memory)
TINY = {"lifetimes": 1, "starts": 300, "iterations": 40}


class Parser(argparse.ArgumentParser):
    """argparse with every error on one line."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


class Straight:
    """Every predator drives both wheels at full speed forward (the top-speed drive)."""

    def reset(self, seeds):
        pass

    def act(self, obs, t):
        return np.ones((len(obs.pose), obs.n_predators, 2))


def task_overrides(text: str) -> list[str]:
    """'pursuit:2' / 'validation:3' -> the task's config overrides; ValueError (one line) otherwise."""
    from cone_mj.tasks.registry import TASKS as FAMILIES

    name, _, value = text.partition(":")
    if name not in FAMILIES or not value.isdigit() or int(value) not in FAMILIES[name].choices:
        allowed = ", ".join(f"{n}:{f.range_text}" for n, f in FAMILIES.items())
        raise ValueError(f"--tasks {text} is not allowed: give NAME:N, one of {allowed}")
    return [f"task={name}", f"task.{FAMILIES[name].selector}={int(value)}"]


def make_plan(protocol: str, task: str, extra: list[str]):
    """The protocol's Plan for a task, and the arena override a task too big for its arena needed (or
    None)."""
    from cone_mj.experiment.cli import compose, validate
    from cone_mj.tasks.registry import get_task

    overrides = [f"protocol={protocol}", *task_overrides(task), *extra]
    cfg = compose(overrides)
    t = cfg.task
    selector = {"team_type": t.team_type} if t.name == "pursuit" else {"task_id": t.task_id}
    need = get_task(t.name, **selector).world.min_arena_side
    bigger = None
    if cfg.protocol.arena_side < need:
        bigger = math.ceil(need / 0.05 - 1e-9) * 0.05
        overrides.append(f"protocol.arena_side={bigger:.2f}")
    return validate(overrides)[1], bigger


def in_range(pose: np.ndarray, n_pred: int, sensor_range: float) -> np.ndarray:
    """(..., R, 3) poses -> (...) bool: some prey within sensor range (surface distance) of some predator."""
    from cone_mj.world.sensors import prey_geometry

    flat = pose.reshape(-1, *pose.shape[-2:])
    dist, _ = prey_geometry(flat[:, :n_pred], flat[:, n_pred:, :2])
    return (dist < sensor_range).any(axis=(1, 2)).reshape(pose.shape[:-2])


def start_share(plan, draws: int) -> float:
    """Share of the world sampler's start positions with a prey in sensor range of some predator."""
    from cone_mj.world.world import World

    world = World(plan.task.world)
    rng = np.random.default_rng(START_SEED)
    starts = np.stack([world.sample_starts(rng) for _ in range(draws)])
    return float(in_range(starts, plan.task.n_predators, plan.task.world.sensor_range).mean())


def live_mask(capture_time: np.ndarray, steps: int) -> np.ndarray:
    """(T, B) iterations an epoch was still running (end_on_capture epochs stop after their capture)."""
    t = np.arange(steps)[:, None]
    return (capture_time[None] < 0) | (t <= capture_time[None])


def team_stats(kind: str, plan, seeds: np.ndarray) -> dict:
    """The heuristic or random teams on one lifetime per seed: in-range iterations, capture and distance."""
    from cone_mj.analysis.baselines import random_teams
    from cone_mj.control import HeuristicPredator, PredatorNet

    ev = plan.factory()
    n_ep, n_pred = ev.n_epochs, ev.n_predators
    teams = random_teams(plan, len(seeds)) if kind == "random" else None
    per_batch = max(1, BATCH_SIMS // n_ep)
    seen = live = 0
    capture, distance = [], []
    for lo in range(0, len(seeds), per_batch):
        part = slice(lo, lo + per_batch)
        policy = HeuristicPredator() if teams is None else PredatorNet(np.repeat(teams[part], n_ep, axis=0))
        sims, epochs = np.repeat(seeds[part], n_ep), np.tile(np.arange(n_ep), len(seeds[part]))
        res = ev.rollout(policy, sims, epochs, trace=True)
        pose = res.trace["pose"]  # (T, B, R, 3), read before each iteration
        mask = live_mask(res.capture_time, len(pose))
        seen += int((in_range(pose, n_pred, ev.task.world.sensor_range) & mask).sum())
        live += int(mask.sum())
        step = np.hypot(*np.moveaxis(np.diff(pose[:, :, :n_pred, :2], axis=0), -1, 0))  # (T-1, B, n_pred)
        distance.append((step * (mask[1:] & mask[:-1])[..., None]).sum(axis=0).mean(axis=1))
        capture.append(res.capture)
    capture, distance = np.concatenate(capture), np.concatenate(distance)
    lifetimes = capture.reshape(len(seeds), n_ep).mean(axis=1)  # a lifetime's capture fitness
    return {
        "in_range": seen / live,
        "capture_mean": float(capture.mean()),
        "capture_sd": float(capture.std()),
        "epochs_with_capture": int(np.count_nonzero(capture > 0)),
        "distance_mean": float(distance.mean()),
        "epochs": len(capture),
        "lifetime_capture_sd": float(lifetimes.std()),
        "lifetimes_with_capture": int(np.count_nonzero(lifetimes > 0)),
    }


def top_speed(plan) -> float:
    """Metres per iteration of a predator driving straight at full speed (median step, after accelerating)."""
    from cone_mj.control.prey import make_prey
    from cone_mj.evaluate.rollout import run_epochs
    from cone_mj.world.world import World

    cfg = dataclasses.replace(plan.task.world, arena_side=CROSS_SIDE)
    task = dataclasses.replace(plan.task, world=cfg, iterations=CROSS_ITERATIONS, end_on_capture=False)
    res = run_epochs(
        World(cfg),
        task,
        Straight(),
        make_prey(plan.factory.prey),
        np.arange(CROSS_SIMS, dtype=np.uint64),
        np.zeros(CROSS_SIMS, dtype=int),
        trace=True,
    )
    xy = res.trace["pose"][CROSS_FROM:, :, : task.n_predators, :2]
    return float(np.median(np.hypot(*np.moveaxis(np.diff(xy, axis=0), -1, 0))))


def measure(protocol: str, task: str, args) -> dict:
    """One row of the regime table."""
    from cone_mj.analysis.baselines import heldout, init_range

    started = time.perf_counter()
    plan, bigger = make_plan(protocol, task, args.overrides)
    w, seeds = plan.task.world, heldout(plan, args.lifetimes)
    heuristic, rand = team_stats("heuristic", plan, seeds), team_stats("random", plan, seeds)
    speed = top_speed(plan)
    p = plan.config["protocol"]
    return {
        "protocol": protocol,
        "task": plan.task.name,
        "n_predators": w.n_predators,
        "n_prey": w.n_prey,
        "k": plan.task.k,
        "physics": w.physics,
        "arena_side": w.arena_side,
        "arena_enlarged_to_fit": bigger is not None,
        "iterations": plan.task.iterations,
        "n_epochs": p["n_epochs"],
        "prey": plan.config["prey"]["name"],
        "approach_weight": plan.task.approach_weight,
        "init": list(init_range(plan)),
        "sensor_range": w.sensor_range,
        "arena_over_sensor": w.arena_side / w.sensor_range,
        "start_in_range": start_share(plan, args.starts),
        "top_speed_m_per_iteration": speed,
        "iterations_to_cross": w.arena_side / speed,
        "heuristic": heuristic,
        "random": rand,
        "heuristic_distance_over_side": heuristic["distance_mean"] / w.arena_side,
        "seconds": round(time.perf_counter() - started, 1),
    }


def _pct(share: float) -> str:
    v = 100 * share
    return f"{v:.0f} %" if v >= 10 else f"{v:.1f} %" if v >= 1 else f"{v:.2f} %"


def table(rows: list[dict]) -> str:
    """The rows as a markdown table."""
    head = (
        "| protocol | task | arena | lifetime | physics | arena / sensor | prey starts in range | "
        "in range: random teams | in range: heuristic | iterations to cross | heuristic distance per epoch / "
        "side | "
        "heuristic capture per epoch (epochs with one) | random capture per epoch (epochs with one) |"
    )
    lines = [head, "|" + "---|" * head.count(" | ") + "---|"]
    for r in rows:
        h, q = r["heuristic"], r["random"]
        tag = r["task"].replace("pursuit/team_type_", "team type ").replace("validation/task_", "validation ")
        arena = f"{r['arena_side']:g} m" + (" (to fit)" if r["arena_enlarged_to_fit"] else "")
        lines.append(
            f"| `{r['protocol']}` | {tag} | {arena} | {r['n_epochs']} x {r['iterations']} | {r['physics']} | "
            f"{r['arena_over_sensor']:.1f} | {_pct(r['start_in_range'])} | {_pct(q['in_range'])} | "
            f"{_pct(h['in_range'])} | {r['iterations_to_cross']:.0f} | "
            f"{r['heuristic_distance_over_side']:.2f} | "
            f"{h['capture_mean']:.3g} +- {h['capture_sd']:.3g} ({h['epochs_with_capture']} of {h['epochs']}) "
            "| "
            f"{q['capture_mean']:.3g} +- {q['capture_sd']:.3g} ({q['epochs_with_capture']} of {q['epochs']}) "
            "|"
        )
    return "\n".join(lines)


def protocols() -> list[str]:
    """Every protocol of conf/protocol/, in the registry's listing order."""
    from cone_mj.core.paths import conf_dir
    from cone_mj.experiment.groups import ordered

    return ordered("protocol", [p.stem for p in (conf_dir() / "protocol").glob("*.yaml")])


def parse(argv) -> argparse.Namespace:
    p = Parser(prog="regime.py", description=__doc__.splitlines()[0])
    p.add_argument("--protocols", nargs="+", default=None, help="default: every protocol of conf/protocol/")
    p.add_argument("--tasks", nargs="+", default=list(TASKS), help="NAME:N, e.g. pursuit:2 validation:3")
    p.add_argument("--lifetimes", type=int, default=20, help="held-out lifetimes per team kind (default 20)")
    p.add_argument("--starts", type=int, default=20_000, help="start-position draws (default 20,000)")
    p.add_argument(
        "--tiny", action="store_true", help="seconds: 1 lifetime, 300 starts, 40 iterations per epoch"
    )
    p.add_argument("--out", type=Path, default=OUT)
    p.add_argument(
        "overrides", nargs="*", default=[], help="config overrides for every row, e.g. protocol.n_epochs=4"
    )
    args = p.parse_args(argv)
    if args.tiny:
        args.lifetimes, args.starts = TINY["lifetimes"], TINY["starts"]
        if not any(o.startswith("protocol.iterations=") for o in args.overrides):
            args.overrides.append(f"protocol.iterations={TINY['iterations']}")
    for key in ("lifetimes", "starts"):
        if getattr(args, key) < 1:
            p.error(f"--{key}={getattr(args, key)} is not allowed: it must be an integer >= 1")
    known = protocols()
    args.protocols = args.protocols or known
    for name in args.protocols:
        if name not in known:
            p.error(f"--protocols {name} is not allowed: choose from {', '.join(known)}")
    try:
        [task_overrides(t) for t in args.tasks]
    except ValueError as e:
        p.error(str(e))
    return args


def main(argv=None) -> dict:
    from cone_mj.experiment.cli import UsageError

    args = parse(argv)
    rows = []
    try:
        for protocol in args.protocols:
            for task in args.tasks:
                rows.append(measure(protocol, task, args))
                print(f"{protocol} {task}: {rows[-1]['seconds']} s", file=sys.stderr)
    except UsageError as e:
        sys.exit(f"regime.py: error: {e}")
    import mujoco

    out = {
        "meta": {
            "lifetimes": args.lifetimes,
            "starts": args.starts,
            "start_seed": START_SEED,
            "overrides": args.overrides,
            "run_seed": 0,
            "mujoco": mujoco.__version__,
            "in_range_rule": "surface distance (centre distance - 2 x 0.0275 m) < sensor_range, some "
            "predator to some prey: what the ring of light sensors sees",
            "top_speed": f"median step of predators driving straight at full speed, iterations "
            f"{CROSS_FROM}-{CROSS_ITERATIONS - 1}, walls {CROSS_SIDE:g} m apart",
            "distance": "sum of a predator's per-iteration steps over an epoch, mean over predators and "
            "epochs",
            "capture": "the capture score per epoch: iterations x prey immobilized (the paper's fitness)",
        },
        "rows": rows,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1) + "\n")
    print(table(rows))
    return out


if __name__ == "__main__":
    main()
