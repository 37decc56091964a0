"""eval=warp against the CPU evaluator (SPEC §11): trajectories, sensing, capture statistics, fitness ranks,
repeats.

    python benchmarks/warp_agreement.py [--device cpu] [--epochs 100] [--teams 64]

Runs every check of cone_mj/evaluate/warp_physics_agreement.py and
warp_evaluation_agreement.py on both physics on one Warp device (Warp's CPU
device on a machine without a GPU): fixed commands
for 50 iterations in open space (max position error against C MuJoCo,
target 1e-4 m), the sensing pass at C MuJoCo's states (IR and contact
decisions), scripted capture scenes (pinned, pushed, squeezed, free), the
heuristic predators' iterations immobilized per epoch on team types 1, 2
and 7 (target: within 15 %), random teams' fitness ranks (target: Spearman
>= 0.9) and the same seed twice (target: identical). Then eval=warp's device
loop (the whole iteration on the device, issue 40) against eval=local and
the host loop: trajectories of random nets in open space (1e-4 m over 50
iterations), a trained team's and the heuristic predators' (--team-types)
capture scores over --epochs epochs (15 %) and --teams random teams' ranks
(Spearman >= 0.9); --no-loop skips them, --loop-only runs only them.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

from cone_mj.evaluate import warp_evaluation_agreement as evaluation_agree
from cone_mj.evaluate import warp_loop_agreement as loop_agree
from cone_mj.evaluate import warp_physics_agreement as physics_agree
from cone_mj.world.config import PHYSICS


def versions() -> dict:
    """The versions the numbers depend on, MuJoCo Warp's and Warp's with them."""
    from cone_mj.core.versions import recorded as run_versions
    from cone_mj.evaluate.warp_device import WARP_PACKAGES

    return run_versions(extra=WARP_PACKAGES)


def versus(c: dict, a: str, b: str) -> str:
    """a's capture score against b's, then the share of epochs with a capture: each relative difference,
    its 95 % paired interval and the verdict against 15 %."""

    def one(tag: str) -> str:
        low, high = c[f"{a}_vs_{b}{tag}_interval"]
        diff = c[f"{a}_vs_{b}{tag}_relative_difference"]
        return f"{diff:+.1%} [{low:+.1%}, {high:+.1%}]: {c[f'{a}_vs_{b}{tag}_within_15']}"

    return f"against {b.replace('_', ' ')} {one('')} (epochs with a capture {one('_share')})"


def heuristic_captures(args, physics: str, team_type: int, device: str) -> dict:
    """The heuristic predators' capture score on the device loop, the host loop and eval=local, printed."""
    h = loop_agree.loop_heuristic_captures(
        team_type, physics, epochs=args.epochs, iterations=args.iterations, device=device
    )
    print(
        f"{physics:6s} device loop, heuristic team type {team_type} over {h['epochs']} epochs: capture score "
        f"local {h['local_mean']:.2f}, host loop {h['host_loop_mean']:.2f}, device loop "
        f"{h['device_loop_mean']:.2f}: {versus(h, 'device_loop', 'local')}, "
        f"{versus(h, 'device_loop', 'host_loop')} (target 15 %); "
        f"epochs with a capture {h['local_epochs_with_capture']:.2f} / "
        f"{h['device_loop_epochs_with_capture']:.2f}",
        flush=True,
    )
    return h


def device_loop(args, device: str) -> list:
    """The device loop's checks against eval=local and the host loop, printed and returned."""
    rows = []
    for physics in args.physics:
        t = loop_agree.loop_trajectory_error(physics, n_worlds=args.trajectory_worlds, device=device)
        print(
            f"{physics:6s} device loop trajectories: max position error {t['max_error_m_device_vs_c']:.2e} m "
            f"against C MuJoCo, {t['max_error_m_device_vs_host_loop']:.2e} m against the host loop over "
            f"{t['iterations']} iterations ({t['worlds']} worlds, {t['touches']} touches; target 1e-4 m)",
            flush=True,
        )
        c = loop_agree.loop_capture_statistics(
            physics, epochs=args.epochs, iterations=args.iterations, device=device
        )
        print(
            f"{physics:6s} device loop, trained team over {c['epochs']} epochs: capture score local "
            f"{c['local_mean']:.2f}, host loop {c['host_loop_mean']:.2f}, device loop "
            f"{c['device_loop_mean']:.2f}: "
            f"{versus(c, 'device_loop', 'local')}, {versus(c, 'device_loop', 'host_loop')} (target 15 %); "
            "epochs "
            f"with a capture {c['local_epochs_with_capture']:.2f} / "
            f"{c['device_loop_epochs_with_capture']:.2f}",
            flush=True,
        )
        heuristic = [heuristic_captures(args, physics, t, device) for t in args.team_types]
        r = loop_agree.loop_rank_agreement(
            physics, teams=args.teams, iterations=args.iterations, device=device
        )
        print(
            f"{physics:6s} device loop, {r['teams']} random teams: Spearman "
            f"{r['spearman_device_vs_local']:.3f} "
            f"against local, {r['spearman_device_vs_host_loop']:.3f} against the host loop (target >= 0.9)",
            flush=True,
        )
        rows.append(
            {"physics": physics, "trajectories": t, "captures": c, "heuristic": heuristic, "ranks": r}
        )
    return rows


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--device", default="cpu")
    p.add_argument("--physics", nargs="+", default=list(PHYSICS), choices=PHYSICS)
    p.add_argument("--team-types", type=int, nargs="+", default=[1, 2, 7])
    p.add_argument("--epochs", type=int, default=100, help="capture statistics: epochs per team type")
    p.add_argument(
        "--iterations", type=int, default=300, help="capture statistics and ranks: iterations per epoch"
    )
    p.add_argument("--teams", type=int, default=64, help="fitness ranks: random teams")
    p.add_argument("--trajectory-worlds", type=int, default=16)
    p.add_argument("--no-loop", action="store_true", help="skip the device loop's checks")
    p.add_argument("--loop-only", action="store_true", help="only the device loop's checks")
    p.add_argument("--out", default="benchmarks/results/warp_agreement_cpu_device.json")
    args = p.parse_args(argv)
    from cone_mj.evaluate.warp_device import resolve_device

    device = resolve_device(args.device)
    started = time.perf_counter()
    out = {
        "config": vars(args),
        "device": device,
        "machine": platform.machine(),
        "versions": versions(),
        "trajectories": [],
        "sensing": [],
        "scripted": [],
        "captures": [],
        "ranks": [],
        "repeats": [],
    }
    out["loop"] = [] if args.no_loop else device_loop(args, device)
    for physics in [] if args.loop_only else args.physics:
        for settle in (True, False) if physics == "wheels" else (True,):
            r = physics_agree.trajectory_error(
                physics, n_worlds=args.trajectory_worlds, settle=settle, device=device
            )
            out["trajectories"].append(r)
            print(
                f"{physics:6s} trajectories{' (settled)' if r['settled'] else '          '}: max position "
                "error "
                f"{r['max_error_m']:.2e} m, heading {r['max_heading_error_rad']:.2e} rad over "
                f"{r['iterations']} "
                f"iterations ({r['worlds']} worlds; target 1e-4 m), IR decision flips "
                f"{r['ir_decision_flips']}",
                flush=True,
            )
        s = physics_agree.sensing_agreement(physics, device=device)
        out["sensing"].append(s)
        print(
            f"{physics:6s} sensing at C states: IR max difference {s['ir_max_diff']:.1e} ({s['ir_hits']} "
            "hits of "
            f"{s['readings']}), IR decision flips {s['ir_decision_flips']} (+{s['ir_threshold_cases']} at "
            "the range), "
            f"contact flips {s['contact_decision_flips']} of {s['contacts']} contacts "
            f"(+{s['contact_threshold_cases']} at 0), distance max difference "
            f"{s['contact_distance_max_diff_m']:.1e} m",
            flush=True,
        )
    for physics in [] if args.loop_only else args.physics:
        r = physics_agree.scripted_captures(physics, device=device)
        out["scripted"].append(r)
        print(
            f"{physics:6s} scripted scenes: {r['touches']} contacts, {r['captures']} captures over "
            f"{r['iterations']} iterations; contact flips {r['touch_flips']}, capture flips "
            f"{r['capture_flips']} "
            f"(+{r['threshold_cases']} at eps)",
            flush=True,
        )
    for physics in [] if args.loop_only else args.physics:
        for team_type in args.team_types:
            c = evaluation_agree.capture_statistics(
                team_type, physics, epochs=args.epochs, iterations=args.iterations, device=device
            )
            out["captures"].append(c)
            print(
                f"{physics:6s} team type {team_type}: iterations immobilized per epoch CPU "
                f"{c['cpu_mean']:.2f} "
                f"(+- {c['cpu_sem']:.2f}), Warp {c['warp_mean']:.2f}: {c['relative_difference']:+.1%} "
                f"(target within 15 %); epochs identical {c['epochs_identical']}/{c['epochs']}",
                flush=True,
            )
    for physics in [] if args.loop_only else args.physics:
        r = evaluation_agree.rank_agreement(
            physics, teams=args.teams, iterations=args.iterations, device=device
        )
        out["ranks"].append(r)
        print(
            f"{physics:6s} {r['teams']} random teams: Spearman fitness {r['spearman_fitness']:.3f}, capture "
            f"fitness {r['spearman_capture_fitness']:.3f} (target >= 0.9)",
            flush=True,
        )
        d = evaluation_agree.repeatability(physics, device=device)
        out["repeats"].append(d)
        print(
            f"{physics:6s} same seed twice on {device}: {'identical' if d['identical'] else 'DIFFERENT'}",
            flush=True,
        )
    out["seconds"] = time.perf_counter() - started
    path = Path(args.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path} ({out['seconds']:.0f} s)")


if __name__ == "__main__":
    main()
