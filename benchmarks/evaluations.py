"""Evaluations per second of the evaluation pool on 1 and 2 workers (team type 2), both physics, in one run.

    python benchmarks/evaluations.py [--teams 120 --epochs 2 --iterations 300 --arena-side 10]

An evaluation is one team's lifetime (n_epochs epochs). Prints the median
wall time of 3 batches per physics and worker count, the speed-up of each
physics, and writes JSON.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

from cone_mj.evaluate.factory import EvaluatorFactory
from cone_mj.evaluate.pools.local import EvaluationPool
from cone_mj.world.config import PHYSICS


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--team-type", type=int, default=2)
    p.add_argument("--teams", type=int, default=120)
    p.add_argument("--epochs", type=int, default=2)
    p.add_argument("--iterations", type=int, default=300)
    p.add_argument("--arena-side", type=float, default=10.0)
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    p.add_argument("--physics", nargs="+", default=list(PHYSICS), choices=PHYSICS)
    p.add_argument("--out", default="benchmarks/results/evaluations.json")
    args = p.parse_args(argv)
    rows = []
    for physics in args.physics:
        factory = EvaluatorFactory.make(
            "pursuit",
            team_type=args.team_type,
            n_epochs=args.epochs,
            prey="braitenberg",
            arena_side=args.arena_side,
            iterations=args.iterations,
            physics=physics,
        )
        rows += _measure(factory, args, physics)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(dict(config=vars(args), rows=rows), indent=2) + "\n")


def _measure(factory, args, physics: str) -> list[dict]:
    """1, 2, ... workers on the same teams: median seconds per batch; results must be identical."""
    n = factory.spec().n_predators
    teams = np.random.default_rng(0).uniform(0, 1, (args.teams, n, 144))
    seeds = np.arange(args.teams, dtype=np.uint64)
    rows, reference = [], None
    for w in args.workers:
        with EvaluationPool(factory, n_workers=w) as pool:
            pool.evaluate(teams[: 2 * w], seeds[: 2 * w])  # warm-up: workers built, code paths hot
            times = []
            for _ in range(3):
                t0 = time.perf_counter()
                res = pool.evaluate(teams, seeds)
                times.append(time.perf_counter() - t0)
        if reference is None:
            reference = res.fitness
        assert np.array_equal(res.fitness, reference), "results differ between worker counts"
        med = statistics.median(times)
        rows.append(
            dict(
                physics=physics,
                workers=w,
                seconds=med,
                evaluations_per_s=args.teams / med,
                sim_iterations_per_s=args.teams * args.epochs * args.iterations / med,
                speedup=rows[0]["seconds"] / med if rows else 1.0,
            )
        )
        print(
            f"{physics:>7} {w} worker(s): {args.teams / med:7.1f} evaluations/s  "
            f"({args.teams * args.epochs * args.iterations / med:9.0f} epoch-iterations/s, median of 3)"
            + (f"  speed-up {rows[-1]['speedup']:.2f}x" if len(rows) > 1 else "")
        )
    return rows


if __name__ == "__main__":
    main()
