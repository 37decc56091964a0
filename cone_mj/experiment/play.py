"""`python -m cone_mj.play`: play one epoch of heuristic predators against a prey, keep the trajectory
and a top view (runs/<time>_play_team<T>_seed<S>/ with trajectory.npz, top.png, summary.json)."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from cone_mj.control import HeuristicPredator
from cone_mj.core import checks
from cone_mj.core.gl import is_gl_error, render_error
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.experiment import rundir
from cone_mj.tasks import get_task


def play(team_type: int = 2, seed: int = 0, prey: str = "braitenberg", runs: str | Path = "runs",
         **overrides) -> tuple[Path, float]:
    """One epoch of team type `team_type` with heuristic predators; returns (run dir, team fitness)."""
    task = get_task("pursuit", team_type=team_type, **overrides)  # validates before anything is written
    seed = checks.seed("seed", seed)
    ev = Evaluator(task, n_epochs=1, prey=prey)
    res = ev.rollout(HeuristicPredator(), [seed], [0], trace=True)
    fitness = float(res.fitness.mean())
    out = rundir.reserve(Path(runs) / f"{rundir.stamp()}_play_team{team_type}_seed{seed}")
    try:
        _write(out, task, ev, res, team_type, seed, prey, fitness)
    except BaseException as e:  # a run directory is whole or absent
        shutil.rmtree(out, ignore_errors=True)
        if is_gl_error(e):
            raise render_error(e) from None
        raise
    return out, fitness


def _write(out: Path, task, ev, res, team_type: int, seed: int, prey: str, fitness: float) -> None:
    """trajectory.npz, top.png and summary.json of one played epoch."""
    tr = {k: v[:, 0] for k, v in res.trace.items()}
    np.savez_compressed(out / "trajectory.npz", names=np.array(ev.world.layout.names), **tr)
    from cone_mj.world.render import save_top_view

    title = f"team type {team_type}, heuristic predators vs {prey} prey, seed {seed}: fitness {fitness:g}"
    save_top_view(ev.world, tr["qpos"][-1], out / "top.png", trails=tr["pose"][..., :2], title=title)
    summary = {"task": task.name, "seed": seed, "prey": prey, "team_fitness": fitness,
               "iterations": task.iterations, "arena_side": task.world.arena_side,
               "captured_iterations": int(res.capture[0])}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")


def main(argv=None) -> int:
    """Command line of `python -m cone_mj.play` (exit code 2 with one line on a bad option value)."""
    parser = argparse.ArgumentParser(prog="python -m cone_mj.play", description=(
        "Play one epoch of heuristic predators against a prey, print the team fitness and write "
        "runs/<time>_play_.../ with trajectory.npz, top.png and summary.json."))
    parser.add_argument("--team-type", type=int, default=2, help="team type 1-10 (paper Table 1), default 2")
    parser.add_argument("--seed", type=int, default=0, help="epoch seed, default 0")
    parser.add_argument("--prey", default="braitenberg", help="braitenberg (default), evolved, or an .npz file")
    parser.add_argument("--arena-side", type=float, default=1.0, help="arena side in m, default 1.0 (the paper: 10)")
    parser.add_argument("--iterations", type=int, default=1000, help="iterations in the epoch, default 1000")
    parser.add_argument("--runs", default="runs", help="parent folder of run directories, default runs/")
    args = parser.parse_args(argv)
    try:
        out, fitness = play(team_type=args.team_type, seed=args.seed, prey=args.prey, runs=args.runs,
                            arena_side=args.arena_side, iterations=args.iterations)
    except ValueError as e:
        print(f"cone_mj.play: error: {e}", file=sys.stderr)
        return 2
    except (RuntimeError, OSError) as e:  # rendering without OpenGL, a full disk, ...
        print(f"cone_mj.play: error: {str(e).splitlines()[0] if str(e) else type(e).__name__}", file=sys.stderr)
        return 1
    print(f"team fitness (iterations with the prey immobilized): {fitness:g}")
    print(f"run directory: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
