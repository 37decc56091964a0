"""Held-out capture fitness of random teams under a protocol: the floor a method's best team must rise above.

    python benchmarks/random_baseline.py [--teams 50] [overrides ...]   e.g. protocol=lab task.team_type=2

Random teams are drawn as the protocol draws generation 0 (its init range, genes U[init_low, init_high]); each
is scored on the runner's 10 held-out lifetimes of seed 0 (`heldout_seeds`), the same lifetimes summary.json's
`test` uses. Prints and writes JSON (benchmarks/results/random_baseline_<protocol>_<physics>.json).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from cone_mj.core.layout import CONTROLLER_GENES
from cone_mj.core.seeds import heldout_seeds
from cone_mj.experiment.cli import validate


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--teams", type=int, default=50)
    p.add_argument("--out", default=None)
    p.add_argument("overrides", nargs="*", default=["protocol=lab"])
    args = p.parse_args(argv)
    _, plan = validate(args.overrides)
    params = plan.make_method().params
    evaluator = plan.factory()
    seeds = heldout_seeds(plan.seed)
    rng = np.random.default_rng(12345)
    capture = []
    for _ in range(args.teams):
        team = rng.uniform(params.init_low, params.init_high, size=(plan.task.n_predators, CONTROLLER_GENES))
        res = evaluator.evaluate(np.repeat(team[None], len(seeds), axis=0), seeds)
        capture.append(float(np.mean(res.capture_fitness)))
    capture = np.array(capture)
    out = {
        "overrides": args.overrides,
        "task": plan.task.name,
        "teams": args.teams,
        "lifetimes": len(seeds),
        "init": [params.init_low, params.init_high],
        "capture_fitness_mean": float(capture.mean()),
        "capture_fitness_sd": float(capture.std()),
        "capture_fitness_max": float(capture.max()),
        "teams_with_capture": int(np.count_nonzero(capture > 0)),
    }
    print(json.dumps(out, indent=2))
    name = f"random_baseline_{plan.config['protocol']['name']}_{plan.task.world.physics}.json"
    path = Path(args.out or Path(__file__).parent / "results" / name)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")
    return out


if __name__ == "__main__":
    main()
