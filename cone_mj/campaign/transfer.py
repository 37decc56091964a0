"""A run's best team on its held-out lifetimes in both physics: does what was learnt transfer?

    python -m cone_mj.campaign.transfer RUN_DIR [--lifetimes 10]

Evaluates RUN_DIR/best_team.npz with the run's own task, protocol and prey on
the held-out lifetimes of summary.json (the same seeds), once in the physics
it was trained in and once in the other, prints both capture fitnesses and
their ratio (other / trained), and writes RUN_DIR/transfer.json.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

from cone_mj import rundir
from cone_mj.core import messages
from cone_mj.core.checks import one_line
from cone_mj.rundir.files import TRANSFER, atomic_write
from cone_mj.world.config import PHYSICS

PROG = "python -m cone_mj.campaign.transfer"


def in_physics(factory, physics: str):
    """The same evaluator recipe with the world's physics replaced."""
    overrides = dict(factory.overrides, physics=physics)
    return dataclasses.replace(factory, overrides=tuple(sorted(overrides.items())))


def transfer(run_dir: str | Path, lifetimes: int = 10) -> dict:
    """Capture fitness and fitness of the run's best team in each physics, trained one first."""
    from cone_mj.core.seeds import heldout_seeds
    from cone_mj.experiment.plan import plan as make_plan

    run_dir = Path(run_dir)
    config, best = run_dir / rundir.CONFIG, run_dir / rundir.BEST_TEAM
    if not config.is_file() or not best.is_file():
        raise ValueError(
            f"RUN_DIR={str(run_dir)!r} is not allowed: it must be a cone_mj run directory "
            f"with {rundir.CONFIG} and {rundir.BEST_TEAM}"
        )
    import yaml

    plan = make_plan(yaml.safe_load(config.read_text()))
    with np.load(best, allow_pickle=False) as f:
        team = np.asarray(f["team"], dtype=float)
    trained = plan.factory.spec().world.physics
    seeds = heldout_seeds(plan.seed, lifetimes)
    teams = np.repeat(team[None], len(seeds), axis=0)
    rows = []
    for physics in (trained, *[p for p in PHYSICS if p != trained]):
        res = in_physics(plan.factory, physics)().evaluate(teams, seeds)
        capture = np.asarray(res.capture_fitness, dtype=float)
        rows.append(
            dict(
                physics=physics,
                trained=physics == trained,
                capture_fitness=float(capture.mean()),
                capture_fitness_sd=float(capture.std()),
                fitness=float(np.mean(res.team_fitness)),
                lifetimes_with_capture=int(np.count_nonzero(capture > 0)),
            )
        )
    base = rows[0]["capture_fitness"]
    ratio = rows[1]["capture_fitness"] / base if base else None
    return dict(run_dir=str(run_dir), lifetimes=len(seeds), rows=rows, transfer_ratio=ratio)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    p.add_argument("run_dir", metavar="RUN_DIR")
    p.add_argument("--lifetimes", type=int, default=10, help="held-out lifetimes (summary.json uses 10)")
    args = p.parse_args(argv)
    try:
        if args.lifetimes < 1:
            raise ValueError(f"--lifetimes={args.lifetimes} is not allowed: it must be an integer >= 1")
        result = transfer(args.run_dir, args.lifetimes)
    except ValueError as e:
        messages.error(one_line(e), PROG)
        return 2
    for r in result["rows"]:
        print(
            f"{r['physics']:>7}{' (trained)' if r['trained'] else '          '}: capture fitness "
            f"{r['capture_fitness']:.4g} +- {r['capture_fitness_sd']:.3g} iterations immobilized per epoch, "
            f"captures in {r['lifetimes_with_capture']}/{result['lifetimes']} lifetimes, "
            f"fitness {r['fitness']:.4g}"
        )
    ratio = result["transfer_ratio"]
    print(
        "transfer ratio (other / trained capture fitness): "
        + ("n/a (no capture when trained)" if ratio is None else f"{ratio:.3f}")
    )
    atomic_write(Path(args.run_dir) / TRANSFER, (json.dumps(result, indent=2) + "\n").encode())
    return 0


if __name__ == "__main__":
    sys.exit(main())
