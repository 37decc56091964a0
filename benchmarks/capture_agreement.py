"""Capture statistics of heuristic predators on both physics: how well the planar model stands in for the
wheels.

    python benchmarks/capture_agreement.py [--epochs 100 --push-force 0.6 --wall-friction 0.3 --robot-friction
    1.0]

For each team type (default 1, 2, 7) the heuristic predators chase the evolved
prey for --epochs epochs (the same start positions on both physics) and the
mean iterations with a prey immobilized per epoch (the paper's capture score)
is compared. Every (push force, wall friction, robot friction) given is tried
on the planar model; the JSON lists all of them and the best (smallest
worst-case relative difference over team types). Defaults: the planar
model's defaults (cone_mj/world/config.py).
"""

from __future__ import annotations

import argparse
import itertools
import json
from pathlib import Path

import numpy as np

from cone_mj.control import HeuristicPredator
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task
from cone_mj.world.config import PLANAR_PUSH_FORCE, ROBOT_FRICTION, WALL_FRICTION


def capture_stats(team_type: int, epochs: int, seed: int, prey: str, **options) -> dict:
    """Mean and spread of the iterations immobilized per epoch, and the share of epochs with a capture."""
    task = get_task("pursuit", team_type=team_type, **options)
    ev = Evaluator(task, n_epochs=1, prey=prey)
    team = ev.rollout(HeuristicPredator(), seeds=[seed] * epochs, epochs=np.arange(epochs)).capture
    return dict(
        mean=float(team.mean()),
        sem=float(team.std(ddof=1) / np.sqrt(epochs)),
        epochs_with_capture=float((team > 0).mean()),
    )


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--team-types", type=int, nargs="+", default=[1, 2, 7])
    p.add_argument("--epochs", type=int, default=100)
    p.add_argument("--iterations", type=int, default=300)
    p.add_argument("--arena-side", type=float, default=1.0)
    p.add_argument("--prey", default="evolved")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--push-force", type=float, nargs="+", default=[PLANAR_PUSH_FORCE])
    p.add_argument("--wall-friction", type=float, nargs="+", default=[WALL_FRICTION["planar"]])
    p.add_argument("--robot-friction", type=float, nargs="+", default=[ROBOT_FRICTION["planar"]])
    p.add_argument("--out", default="benchmarks/results/capture_agreement.json")
    args = p.parse_args(argv)
    world = dict(arena_side=args.arena_side, iterations=args.iterations)
    common = dict(epochs=args.epochs, seed=args.seed, prey=args.prey)
    wheels = {t: capture_stats(t, physics="wheels", **common, **world) for t in args.team_types}
    for t, s in wheels.items():
        print(
            f"wheels                                 team type {t:2d}: {s['mean']:6.2f} +- {s['sem']:.2f} "
            f"iterations immobilized per epoch ({s['epochs_with_capture']:.0%} of epochs)"
        )
    variants = []
    for pf, wf, rf in itertools.product(args.push_force, args.wall_friction, args.robot_friction):
        planar = {
            t: capture_stats(
                t, physics="planar", push_force=pf, wall_friction=wf, robot_friction=rf, **common, **world
            )
            for t in args.team_types
        }
        ratio = {
            t: planar[t]["mean"] / wheels[t]["mean"] if wheels[t]["mean"] else float("nan")
            for t in args.team_types
        }
        worst = max(abs(r - 1) for r in ratio.values())
        variants.append(
            dict(push_force=pf, wall_friction=wf, robot_friction=rf, planar=planar, ratio=ratio, worst=worst)
        )
        for t in args.team_types:
            print(
                f"planar push {pf:.2f} N wall {wf:.2f} robot {rf:.2f} team type {t:2d}: "
                f"{planar[t]['mean']:6.2f} +- "
                f"{planar[t]['sem']:.2f} ({planar[t]['epochs_with_capture']:.0%}), ratio {ratio[t]:.3f}"
            )
        print(f"  worst relative difference {worst:.1%}")
    best = min(variants, key=lambda v: v["worst"])
    print(
        f"best: push_force={best['push_force']} wall_friction={best['wall_friction']} "
        f"robot_friction={best['robot_friction']}: "
        f"worst {best['worst']:.1%} ({'within' if best['worst'] <= 0.15 else 'outside'} 15 %)"
    )
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(
        json.dumps(dict(config=vars(args), wheels=wheels, variants=variants, best=best), indent=2) + "\n"
    )


if __name__ == "__main__":
    main()
