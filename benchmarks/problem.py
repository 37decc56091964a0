"""What the public Problem adds to an evaluation (issue 39; target: `Problem.evaluate` at most 1.05x the pool
the built-in methods evaluate with, on the same teams and training starts).

    python benchmarks/problem.py [--protocol smoke] [--teams 24] [--rounds 15] [--workers 0] [--out FILE]

Interleaved rounds (which goes first alternates): the same random teams, uniform over the protocol's initial
range, evaluated through `Problem.evaluate` and through the plan's own pool (experiment/run.make_pool) on the
generation's training seeds; the fitness must be equal. One untimed round first starts both pools. Prints the
medians and their ratio; writes benchmarks/results/problem.json (--out).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

OUT = Path(__file__).parent / "results" / "problem.json"


class Parser(argparse.ArgumentParser):
    """argparse with every error on one line."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def main(argv=None) -> dict:
    p = Parser(prog="python benchmarks/problem.py", description=__doc__.splitlines()[0])
    p.add_argument("--protocol", default="smoke")
    p.add_argument("--teams", type=int, default=24, help="teams per round")
    p.add_argument("--rounds", type=int, default=15, help="timed rounds")
    p.add_argument("--workers", type=int, default=0, help="the pool's workers (0: in this process)")
    p.add_argument("--out", type=Path, default=OUT)
    args = p.parse_args(argv)

    import numpy as np

    from cone_mj import Problem
    from cone_mj.experiment.run import make_pool

    # generations enough that the budget never stops the rounds
    overrides = {"protocol.generations": (args.rounds + 1) * args.teams, "workers": args.workers}
    rng = np.random.default_rng(0)
    own, direct = [], []
    with Problem(task="pursuit", protocol=args.protocol, seed=0, **overrides) as problem:
        lo, hi = problem.init_range
        pool = make_pool(problem.plan)
        try:
            for r in range(args.rounds + 1):
                teams = rng.uniform(lo, hi, (args.teams, *problem.team_shape))
                seeds = problem.training_seeds(args.teams)
                times = {}
                for which in ("problem", "pool") if r % 2 == 0 else ("pool", "problem"):
                    t = time.perf_counter()
                    if which == "problem":
                        got = problem.evaluate(teams)
                    else:
                        want = np.asarray(pool.evaluate(teams, seeds).team_fitness, float)
                    times[which] = time.perf_counter() - t
                if not np.array_equal(got, want):
                    raise SystemExit(f"round {r}: Problem.evaluate differs from the pool's fitness")
                if r:  # round 0 starts the pools
                    own.append(times["problem"])
                    direct.append(times["pool"])
        finally:
            pool.close()
    data = {
        "protocol": args.protocol,
        "teams": args.teams,
        "rounds": args.rounds,
        "workers": args.workers,
        "problem_median_s": statistics.median(own),
        "pool_median_s": statistics.median(direct),
        "ratio": statistics.median(own) / statistics.median(direct),
        "fitness_equal": True,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(data, indent=2) + "\n")
    print(
        f"Problem.evaluate {data['problem_median_s'] * 1e3:.1f} ms, "
        f"the pool {data['pool_median_s'] * 1e3:.1f} ms "
        f"(medians of {args.rounds} rounds of {args.teams} teams, protocol {args.protocol}): "
        f"ratio {data['ratio']:.3f}"
    )
    return data


if __name__ == "__main__":
    main()
