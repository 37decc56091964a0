"""Throughput of the world on both physics, in one run: bare physics vs the fast evaluator vs dm_control.

For each team type and physics: (a) bare mujoco.mj_step on the model with constant controls, one MjData, (a')
the same on mujoco.batch with as many simulations as (b), (a'') a' plus the one sensing pass per iteration
(the physics the evaluator needs), (b) a full fast-evaluator iteration (controllers, sensors read once,
capture, scoring, behaviour labels) on mujoco.batch, (c) a Python loop over the dm_control environment with
the same controllers, (d) the vector env (cone_mj.make_vec, as many environments as (b) in one mujoco.batch)
driven by the same controllers through its observations, per environment step. The wheel model is also run the
way it was before sensors were read once per iteration ("before": every sensor evaluated in every substep),
the baseline of the speed-ups. Variants are timed interleaved, `--repeats` rounds, and the medians of the
process CPU time are reported (the machine is shared; CPU time is what one core spends). Prints per-iteration
costs and ratios; writes JSON.

    python benchmarks/throughput.py [--team-types 1 2 5 10] [--out benchmarks/results/throughput.json]
    python benchmarks/throughput.py --vec-env --team-types 2 10 --out benchmarks/results/vec_env.json  # b, c,
    d only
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
from cone_mj.world.config import PHYSICS
from cone_mj.world.sim import BatchSim, DataSim
from cone_mj.world.world import World

CONSTANT = np.array([0.8, 0.6])  # wheel commands of the bare runs: wide circles


class SensingEverySubstep(BatchSim):
    """BatchSim as before sensors were read once: every sensor evaluated inside every substep."""

    def __init__(self, model, nsim, nthread=1):
        super().__init__(model, nsim, nthread)
        self._flags[:] = self._step_flags = 0

    def sense(self, ids=None):
        pass  # the last substep already evaluated them (at the state before it)


def bare_step(world: World, iterations: int):
    """A callable running `iterations` iterations of n_substeps mj_step, constant controls, one MjData."""
    data = mujoco.MjData(world.model)
    sim = DataSim(world.model, data)
    world.place(sim, world.sample_starts(np.random.default_rng(0))[None])
    world.command(sim, np.broadcast_to(CONSTANT, (1, world.cfg.n_robots, 2)))
    n = world.cfg.n_substeps
    return lambda: mujoco.mj_step(world.model, data, n * iterations), iterations


def bare_batch_step(world: World, sims: int, iterations: int, sense: bool = False):
    """Bare mujoco.batch stepping of `sims` simulations, constant controls (sense: + the sensing pass)."""
    sim = BatchSim(world.model, sims)
    rng = np.random.default_rng(0)
    world.place(sim, np.stack([world.sample_starts(rng) for _ in range(sims)]))
    world.command(sim, np.broadcast_to(CONSTANT, (sims, world.cfg.n_robots, 2)))
    n = world.cfg.n_substeps

    def go():
        for _ in range(iterations):
            sim.step(n)
            if sense:
                sim.sense()

    return go, sims * iterations


def evaluator_step(task, sims: int, iterations: int, before: bool = False):
    """The fast evaluator on a batch of `sims` epochs (before=True: sensors in every substep)."""
    ev = Evaluator(task, n_epochs=1, prey="braitenberg", max_sims=sims)
    genomes = np.random.default_rng(1).uniform(-1, 1, (sims, task.n_predators, 144))
    if before:
        import cone_mj.evaluate.rollout as rollout

        def go():
            real, rollout.BatchSim = rollout.BatchSim, SensingEverySubstep
            try:
                ev.evaluate(genomes, np.arange(sims))
            finally:
                rollout.BatchSim = real

        return go, sims * iterations
    return (lambda: ev.evaluate(genomes, np.arange(sims))), sims * iterations


def env_step(kw, opts, iterations: int):
    """A Python loop over the dm_control environment, one episode."""
    env = cone_mj.load("pursuit", seed=0, prey="braitenberg", **kw, **opts)
    n = env.action_spec().shape[0]
    net = PredatorNet(np.random.default_rng(1).uniform(-1, 1, (1, n, 144)))

    def go():
        ts = env.reset()
        net.reset()
        t = 0
        while not ts.last():
            ts = env.step(net.act(as_observation(ts.observation, n), t)[0])
            t += 1

    return go, iterations


def vector_env_step(kw, opts, sims: int, iterations: int):
    """The vector env: `sims` environments reset and stepped for one episode, the actions of predator nets."""
    envs = cone_mj.make_vec("pursuit", sims, seed=0, prey="braitenberg", **kw, **opts)
    n = envs.single_action_space.shape[0]
    net = PredatorNet(np.random.default_rng(1).uniform(-1, 1, (sims, n, 144)))

    def go():
        obs, _ = envs.reset(seed=0)
        net.reset()
        for t in range(iterations):
            obs, *_ = envs.step(net.act(as_observation(obs, n), t))

    return go, sims * iterations


def vec_env_rows(args, opts) -> list[dict]:
    """(b) the evaluator, (c) the dm_control loop and (d) the vector env, both physics side by side."""
    rows = []
    print(
        f"{'team':>4} {'physics':>7} {'b: evaluator':>12} {'c: dm_env':>10} {'d: vec env':>10} "
        f"{'d steps/s':>10} "
        f"{'c/d':>5} {'d/b':>5}"
    )
    for tt in args.team_types:
        variants = {}
        for physics in PHYSICS:
            task = get_task("pursuit", team_type=tt, physics=physics, **opts)
            kw = {"team_type": tt, "physics": physics}
            variants[physics, "b"] = evaluator_step(task, args.sims, args.iterations)
            variants[physics, "c"] = env_step(kw, opts, args.iterations)
            variants[physics, "d"] = vector_env_step(kw, opts, args.sims, args.iterations)
        t = measure(variants, args.repeats)
        for physics in PHYSICS:
            b, c, d = (t[physics, k] for k in ("b", "c", "d"))
            rows.append(
                dict(
                    team_type=tt,
                    physics=physics,
                    evaluator_s=b,
                    dm_control_s=c,
                    vector_env_s=d,
                    vector_env_steps_per_s=1 / d,
                    ratio_c_over_d=c / d,
                    ratio_d_over_b=d / b,
                )
            )
            print(
                f"{tt:>4} {physics:>7} {b * 1e6:>10.1f}us {c * 1e6:>8.1f}us {d * 1e6:>8.1f}us {1 / d:>10.0f} "
                f"{c / d:>5.2f} {d / b:>5.2f}"
            )
    return rows


def measure(variants: dict, repeats: int) -> dict:
    """Median CPU seconds per unit of each variant, timed interleaved over `repeats` rounds."""
    times = {k: [] for k in variants}
    for fn, _ in variants.values():
        fn()  # warm-up
    for _ in range(repeats):
        for k, (fn, units) in variants.items():
            t0 = time.process_time()
            fn()
            times[k].append((time.process_time() - t0) / units)
    return {k: statistics.median(v) for k, v in times.items()}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--team-types", type=int, nargs="+", default=[1, 2, 5, 10])
    p.add_argument("--iterations", type=int, default=100)
    p.add_argument("--sims", type=int, default=256, help="epochs per evaluator batch (lab runs: about 300)")
    p.add_argument("--arena-side", type=float, default=10.0)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", default="benchmarks/results/throughput.json")
    p.add_argument(
        "--vec-env", action="store_true", help="only (b), (c) and (d): the vector env's comparison"
    )
    args = p.parse_args(argv)
    opts = dict(arena_side=args.arena_side, iterations=args.iterations)
    if args.vec_env:
        return write(
            args, vec_env_rows(args, opts), get_task("pursuit", team_type=args.team_types[0], **opts)
        )
    rows = []
    head = (
        f"{'team':>4} {'physics':>7} {'a: mj_step':>11} {'a: batch':>10} {'a+sense':>9} {'b: evaluator':>12} "
        f"{'c: dm_env':>10} {'d: vec env':>10} {'b/a':>5} {'b/a_bt':>6} {'b/a+s':>6} {'c/b':>5} {'c/d':>5} "
        f"{'d/b':>5} "
        f"{'before/b':>8} {'b/b_wheels':>10}"
    )
    print(head)
    for tt in args.team_types:
        variants, tasks = {}, {}
        for physics in PHYSICS:
            task = tasks[physics] = get_task("pursuit", team_type=tt, physics=physics, **opts)
            world = World(task.world)
            variants[physics, "a"] = bare_step(world, args.iterations)
            variants[physics, "a_batch"] = bare_batch_step(world, args.sims, args.iterations)
            variants[physics, "a_sense"] = bare_batch_step(world, args.sims, args.iterations, sense=True)
            variants[physics, "b"] = evaluator_step(task, args.sims, args.iterations)
            variants[physics, "c"] = env_step({"team_type": tt, "physics": physics}, opts, args.iterations)
            variants[physics, "d"] = vector_env_step(
                {"team_type": tt, "physics": physics}, opts, args.sims, args.iterations
            )
        variants["before", "b"] = evaluator_step(tasks["wheels"], args.sims, args.iterations, before=True)
        t = measure(variants, args.repeats)
        before = t["before", "b"]
        for physics in PHYSICS:
            a, ab, asn, b, c, d = (t[physics, k] for k in ("a", "a_batch", "a_sense", "b", "c", "d"))
            robots = tasks[physics].world.n_robots
            row = dict(
                team_type=tt,
                physics=physics,
                robots=robots,
                bare_mj_step_s=a,
                bare_batch_step_s=ab,
                bare_batch_step_and_sense_s=asn,
                evaluator_s=b,
                dm_control_s=c,
                vector_env_s=d,
                evaluator_before_s=before,
                ratio_c_over_d=c / d,
                ratio_d_over_b=d / b,
                ratio_b_over_a=b / a,
                ratio_b_over_a_batch=b / ab,
                ratio_b_over_a_sense=b / asn,
                ratio_c_over_b=c / b,
                speedup_over_before=before / b,
                ratio_to_wheels=b / t["wheels", "b"],
                robot_iterations_per_s=robots / b,
                real_time_factor=tasks[physics].world.iteration_time / b,
            )
            rows.append(row)
            print(
                f"{tt:>4} {physics:>7} {a * 1e6:>9.1f}us {ab * 1e6:>8.1f}us {asn * 1e6:>7.1f}us "
                f"{b * 1e6:>10.1f}us "
                f"{c * 1e6:>8.1f}us {d * 1e6:>8.1f}us {b / a:>5.2f} {b / ab:>6.2f} {b / asn:>6.2f} "
                f"{c / b:>5.2f} "
                f"{c / d:>5.2f} {d / b:>5.2f} {before / b:>8.2f} "
                f"{b / t['wheels', 'b']:>10.2f}"
            )
        print(
            f"{tt:>4} {'before':>7} {'':>11} {'':>10} {'':>9} {before * 1e6:>10.1f}us   "
            "(wheels, sensors in every substep)"
        )
    write(args, rows, tasks["wheels"])


def write(args, rows: list[dict], task) -> None:
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    meta = dict(
        mujoco=mujoco.__version__,
        python=platform.python_version(),
        machine=platform.machine(),
        timer="process CPU time, median of interleaved repeats",
        repeats=args.repeats,
        n_substeps=task.world.n_substeps,
        timestep=task.world.timestep,
        sims=args.sims,
        iterations=args.iterations,
        arena_side=args.arena_side,
    )
    out.write_text(json.dumps(dict(meta=meta, rows=rows), indent=2) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
