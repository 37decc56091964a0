"""Command line: `python -m cone_mj` / `cone-mj`. For now it plays one epoch (see cone_mj.play)."""

from __future__ import annotations

import argparse
import sys


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="cone-mj", description=(
        "Play one epoch of heuristic predators against a prey, print the team fitness and write "
        "runs/<time>_play_.../ with trajectory.npz, top.png and summary.json."))
    parser.add_argument("--team-type", type=int, default=2, help="team type 1-10 (paper Table 1), default 2")
    parser.add_argument("--seed", type=int, default=0, help="epoch seed, default 0")
    parser.add_argument("--prey", default="braitenberg", help="braitenberg (default), evolved, or an .npz file")
    parser.add_argument("--arena-side", type=float, default=1.0, help="arena side in m, default 1.0 (the paper: 10)")
    parser.add_argument("--iterations", type=int, default=1000, help="iterations in the epoch, default 1000")
    parser.add_argument("--runs", default="runs", help="parent folder of run directories, default runs/")
    args = parser.parse_args(argv)
    from cone_mj.play import play

    try:
        out, fitness = play(team_type=args.team_type, seed=args.seed, prey=args.prey, runs=args.runs,
                            arena_side=args.arena_side, iterations=args.iterations)
    except ValueError as e:
        print(f"cone-mj: error: {e}", file=sys.stderr)
        return 2
    print(f"team fitness (iterations with the prey immobilized): {fitness:g}")
    print(f"run directory: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
