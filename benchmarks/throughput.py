"""Throughput of the world, in one run: bare mj_step vs the fast evaluator vs the dm_control loop.

For each team type: (a) bare mujoco.mj_step on the same model with constant
controls, (b) a full fast-evaluator iteration (controllers, sensors, capture,
scoring, behaviour labels) on mujoco.batch, (c) a Python loop over the
dm_control environment with the same controllers. Prints per-iteration
medians, robot-iterations/s, the real-time factor and the ratios b/a, c/b,
and writes JSON.

    python benchmarks/throughput.py [--team-types 1 2 5 10] [--out benchmarks/results/throughput.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import mujoco
import numpy as np

import cone_mj
from cone_mj.control import PredatorNet
from cone_mj.env import as_observation
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task
from cone_mj.world.sim import DataSim
from cone_mj.world.world import World

CONSTANT = np.array([0.8, 0.6])  # wheel commands of the bare runs: wide circles


def _median(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def bare_step(world: World, iterations: int) -> float:
    """Seconds per iteration of n_substeps mj_step calls, constant controls, one MjData."""
    data = mujoco.MjData(world.model)
    sim = DataSim(world.model, data)
    world.place(sim, world.sample_starts(np.random.default_rng(0))[None])
    world.command(sim, np.broadcast_to(CONSTANT, (1, world.cfg.n_robots, 2)))
    n = world.cfg.n_substeps

    def go():
        for _ in range(iterations):
            mujoco.mj_step(world.model, data, n)

    return _median(go, 5) / iterations


def bare_batch_step(world: World, sims: int, iterations: int) -> float:
    """Seconds per simulation-iteration of bare mujoco.batch stepping, constant controls."""
    from cone_mj.world.sim import BatchSim

    sim = BatchSim(world.model, sims)
    rng = np.random.default_rng(0)
    world.place(sim, np.stack([world.sample_starts(rng) for _ in range(sims)]))
    world.command(sim, np.broadcast_to(CONSTANT, (sims, world.cfg.n_robots, 2)))
    n = world.cfg.n_substeps

    def go():
        for _ in range(iterations):
            sim.step(n)

    return _median(go, 5) / (sims * iterations)


def evaluator_step(task, sims: int, iterations: int) -> float:
    """Seconds per simulation-iteration of the fast evaluator on a batch of `sims` epochs."""
    ev = Evaluator(task, n_epochs=1, prey="braitenberg", max_sims=sims)
    genomes = np.random.default_rng(1).uniform(-1, 1, (sims, task.n_predators, 144))

    def go():
        ev.evaluate(genomes, np.arange(sims))

    return _median(go, 5) / (sims * iterations)


def env_step(name, kw, opts, iterations: int) -> float:
    """Seconds per iteration of a Python loop over the dm_control environment."""
    env = cone_mj.load(name, seed=0, prey="braitenberg", **kw, **opts)
    n = env.action_spec().shape[0]
    net = PredatorNet(np.random.default_rng(1).uniform(-1, 1, (1, n, 144)))

    def go():
        ts = env.reset()
        net.reset()
        t = 0
        while not ts.last():
            ts = env.step(net.act(as_observation(ts.observation, n), t)[0])
            t += 1

    return _median(go, 5) / iterations


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--team-types", type=int, nargs="+", default=[1, 2, 5, 10])
    p.add_argument("--iterations", type=int, default=200)
    p.add_argument("--sims", type=int, default=128, help="epochs per evaluator batch")
    p.add_argument("--arena-side", type=float, default=10.0)
    p.add_argument("--out", default="benchmarks/results/throughput.json")
    args = p.parse_args(argv)
    opts = dict(arena_side=args.arena_side, iterations=args.iterations)
    rows = []
    print(f"{'team':>4} {'robots':>6} {'a: mj_step':>12} {'a: batch':>10} {'b: evaluator':>13} {'c: dm_env':>10} "
          f"{'b/a':>6} {'b/a_bt':>6} {'c/b':>6} {'robot-it/s (b)':>15} {'RTF (b)':>8}")
    for tt in args.team_types:
        task = get_task("pursuit", team_type=tt, **opts)
        world = World(task.world)
        a = bare_step(world, args.iterations)
        a_batch = bare_batch_step(world, args.sims, args.iterations)
        b = evaluator_step(task, args.sims, args.iterations)
        c = env_step("pursuit", {"team_type": tt}, opts, args.iterations)
        robots = task.world.n_robots
        row = dict(team_type=tt, robots=robots, bare_mj_step_s=a, bare_batch_step_s=a_batch,
                   evaluator_s=b, dm_control_s=c, ratio_b_over_a=b / a, ratio_b_over_a_batch=b / a_batch, ratio_c_over_b=c / b, robot_iterations_per_s=robots / b,
                   real_time_factor=task.world.iteration_time / b,
                   real_time_factor_bare=task.world.iteration_time / a)
        rows.append(row)
        print(f"{tt:>4} {robots:>6} {a * 1e6:>10.1f}us {a_batch * 1e6:>8.1f}us {b * 1e6:>11.1f}us "
              f"{c * 1e6:>8.1f}us {b / a:>6.2f} {b / a_batch:>6.2f} {c / b:>6.2f} {robots / b:>15.0f} {task.world.iteration_time / b:>8.0f}")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    meta = dict(mujoco=mujoco.__version__, python=platform.python_version(), machine=platform.machine(),
                n_substeps=task.world.n_substeps, timestep=task.world.timestep, sims=args.sims,
                iterations=args.iterations, arena_side=args.arena_side)
    out.write_text(json.dumps(dict(meta=meta, rows=rows), indent=2) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
