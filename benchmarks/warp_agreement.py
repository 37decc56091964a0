"""eval=warp against the CPU evaluator (SPEC §11): trajectories, sensing, capture statistics, fitness ranks, repeats.

    python benchmarks/warp_agreement.py [--device cpu] [--epochs 100] [--teams 64]

Runs every check of cone_mj/evaluate/warp_agreement.py on both physics on
one Warp device (Warp's CPU device on a machine without a GPU): fixed commands
for 50 iterations in open space (max position error against C MuJoCo,
target 1e-4 m), the sensing pass at C MuJoCo's states (IR and contact
decisions), scripted capture scenes (pinned, pushed, squeezed, free), the
heuristic predators' iterations immobilized per epoch on team types 1, 2
and 7 (target: within 15 %), random teams' fitness ranks (target: Spearman
>= 0.9) and the same seed twice (target: identical).
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

from cone_mj.evaluate import warp_agreement as agree
from cone_mj.world.config import PHYSICS


def versions() -> dict:
    """The versions the numbers depend on, MuJoCo Warp's and Warp's with them."""
    from cone_mj.evaluate.warp_device import WARP_PACKAGES
    from cone_mj.rundir import versions as run_versions

    return run_versions(extra=WARP_PACKAGES)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--physics", nargs="+", default=list(PHYSICS), choices=PHYSICS)
    p.add_argument("--team-types", type=int, nargs="+", default=[1, 2, 7])
    p.add_argument("--epochs", type=int, default=100, help="capture statistics: epochs per team type")
    p.add_argument("--iterations", type=int, default=300, help="capture statistics and ranks: iterations per epoch")
    p.add_argument("--teams", type=int, default=64, help="fitness ranks: random teams")
    p.add_argument("--trajectory-worlds", type=int, default=16)
    p.add_argument("--out", default="benchmarks/results/warp_agreement_cpu_device.json")
    args = p.parse_args(argv)
    from cone_mj.evaluate.warp_device import resolve_device

    device = resolve_device(args.device)
    started = time.perf_counter()
    out = {"config": vars(args), "device": device, "machine": platform.machine(), "versions": versions(),
           "trajectories": [], "sensing": [], "scripted": [], "captures": [], "ranks": [], "repeats": []}
    for physics in args.physics:
        for settle in ((True, False) if physics == "wheels" else (True,)):
            r = agree.trajectory_error(physics, n_worlds=args.trajectory_worlds, settle=settle, device=device)
            out["trajectories"].append(r)
            print(f"{physics:6s} trajectories{' (settled)' if r['settled'] else '          '}: max position error "
                  f"{r['max_error_m']:.2e} m, heading {r['max_heading_error_rad']:.2e} rad over {r['iterations']} "
                  f"iterations ({r['worlds']} worlds; target 1e-4 m), IR decision flips {r['ir_decision_flips']}",
                  flush=True)
        s = agree.sensing_agreement(physics, device=device)
        out["sensing"].append(s)
        print(f"{physics:6s} sensing at C states: IR max difference {s['ir_max_diff']:.1e} ({s['ir_hits']} hits of "
              f"{s['readings']}), IR decision flips {s['ir_decision_flips']} (+{s['ir_threshold_cases']} at the range), "
              f"contact flips {s['contact_decision_flips']} of {s['contacts']} contacts "
              f"(+{s['contact_threshold_cases']} at 0), distance max difference {s['contact_distance_max_diff_m']:.1e} m",
              flush=True)
    for physics in args.physics:
        r = agree.scripted_captures(physics, device=device)
        out["scripted"].append(r)
        print(f"{physics:6s} scripted scenes: {r['touches']} contacts, {r['captures']} captures over "
              f"{r['iterations']} iterations; contact flips {r['touch_flips']}, capture flips {r['capture_flips']} "
              f"(+{r['threshold_cases']} at eps)", flush=True)
    for physics in args.physics:
        for team_type in args.team_types:
            c = agree.capture_statistics(team_type, physics, epochs=args.epochs, iterations=args.iterations,
                                         device=device)
            out["captures"].append(c)
            print(f"{physics:6s} team type {team_type}: iterations immobilized per epoch CPU {c['cpu_mean']:.2f} "
                  f"(+- {c['cpu_sem']:.2f}), Warp {c['warp_mean']:.2f}: {c['relative_difference']:+.1%} "
                  f"(target within 15 %); epochs identical {c['epochs_identical']}/{c['epochs']}", flush=True)
    for physics in args.physics:
        r = agree.rank_agreement(physics, teams=args.teams, iterations=args.iterations, device=device)
        out["ranks"].append(r)
        print(f"{physics:6s} {r['teams']} random teams: Spearman fitness {r['spearman_fitness']:.3f}, capture "
              f"fitness {r['spearman_capture_fitness']:.3f} (target >= 0.9)", flush=True)
        d = agree.repeatability(physics, device=device)
        out["repeats"].append(d)
        print(f"{physics:6s} same seed twice on {device}: {'identical' if d['identical'] else 'DIFFERENT'}", flush=True)
    out["seconds"] = time.perf_counter() - started
    path = Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path} ({out['seconds']:.0f} s)")


if __name__ == "__main__":
    main()
