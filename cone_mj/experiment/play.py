"""`python -m cone_mj.play`: play one epoch of heuristic predators against a prey, keep the trajectory
and a top view (runs/<time>_play_team<T>_seed<S>/ with trajectory.npz, top.png, summary.json); with
--team RUN_DIR, replay a run's best team to a capture video (cone_mj.analysis.video)."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from cone_mj import rundir
from cone_mj.control import HeuristicPredator
from cone_mj.core import checks, messages
from cone_mj.core.gl import is_gl_error, render_error
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task

PROG = "cone_mj.play"  # the name its error lines carry

# an epoch played or filmed here is traced (and framed) whole in memory: at most 10 of the paper's epochs
MAX_ITERATIONS = 10_000


def play(
    team_type: int = 2, seed: int = 0, prey: str = "braitenberg", runs: str | Path = "runs", **overrides
) -> tuple[Path, float]:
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
    summary = {
        "task": task.name,
        "seed": seed,
        "prey": prey,
        "team_fitness": fitness,
        "iterations": task.iterations,
        "arena_side": task.world.arena_side,
        "captured_iterations": int(res.capture[0]),
    }
    (out / rundir.SUMMARY).write_text(json.dumps(summary, indent=2) + "\n")


def play_team(
    run_dir: str | Path,
    video: str | Path | None = None,
    epochs: int | None = None,
    seed: int | None = None,
    iterations: int | None = None,
    runs: str | Path = "runs",
) -> tuple[Path, dict]:
    """Replay a run's best team to an MP4 and PNG (default runs/<time>_play_<run>/capture.mp4); (mp4,
    summary)."""
    from cone_mj.analysis.video import load_best_team, render_capture

    load_best_team(run_dir)  # a bad run directory or team: one line before anything is written
    if epochs is not None:
        checks.integer("--epochs", epochs, 1)
    if seed is not None:
        checks.seed("--seed", seed)
    if iterations is not None:
        checks.integer("--iterations", iterations, 1, MAX_ITERATIONS)
    out_dir = None
    if video is None:
        out_dir = rundir.reserve(Path(runs) / f"{rundir.stamp()}_play_{Path(run_dir).resolve().name}")
        video = out_dir / rundir.VIDEO
    try:
        mp4, _, summary = render_capture(run_dir, video, epochs, seed, iterations=iterations)
        if out_dir is not None:
            (out_dir / rundir.SUMMARY).write_text(json.dumps(summary, indent=2) + "\n")
    except BaseException as e:
        if out_dir is not None:
            shutil.rmtree(out_dir, ignore_errors=True)
        if is_gl_error(e):
            raise render_error(e) from None
        raise
    return mp4, summary


def main(argv=None) -> int:
    """Command line of `python -m cone_mj.play` (exit code 2 with one line on a bad option value)."""
    parser = argparse.ArgumentParser(
        prog="python -m cone_mj.play",
        description=(
            "Play one epoch of heuristic predators against a prey, print the team fitness and write "
            "runs/<time>_play_.../ with trajectory.npz, top.png and summary.json; with --team RUN_DIR, "
            "replay that "
            "run's best team in its own settings to an MP4 with the capture marked, and a PNG of the first "
            "capture."
        ),
    )
    parser.add_argument("--team", metavar="RUN_DIR", help="replay the best team of this run directory")
    parser.add_argument(
        "--video",
        metavar="OUT.mp4",
        help="with --team: the MP4 to write (its PNG beside it); default runs/<time>_play_<run>/capture.mp4",
    )
    parser.add_argument(
        "--epochs", type=int, help="with --team: epochs to replay, default the run's epochs per lifetime"
    )
    parser.add_argument("--team-type", type=int, help="team type 1-10 (paper Table 1), default 2")
    parser.add_argument(
        "--seed", type=int, help="epoch seed, default 0 (with --team: the run's first held-out lifetime)"
    )
    parser.add_argument("--prey", help="braitenberg (default), evolved, or an .npz file")
    parser.add_argument("--arena-side", type=float, help="arena side in m, default 1.0 (the paper: 10)")
    parser.add_argument(
        "--iterations", type=int, help="iterations in the epoch, default 1000 (with --team: the run's)"
    )
    parser.add_argument("--runs", default="runs", help="parent folder of run directories, default runs/")
    args = parser.parse_args(argv)
    try:
        if args.team is not None:
            for flag in ("team_type", "prey", "arena_side"):
                if getattr(args, flag) is not None:
                    raise ValueError(
                        f"--{flag.replace('_', '-')} is not allowed with --team: the run's config.yaml sets "
                        "it"
                    )
            mp4, summary = play_team(
                args.team, args.video, args.epochs, args.seed, args.iterations, args.runs
            )
        else:
            for flag in ("video", "epochs"):
                if getattr(args, flag) is not None:
                    raise ValueError(f"--{flag} is not allowed without --team RUN_DIR")
            if args.iterations is not None:
                checks.integer("--iterations", args.iterations, 1, MAX_ITERATIONS)
            out, fitness = play(
                team_type=2 if args.team_type is None else args.team_type,
                seed=0 if args.seed is None else args.seed,
                prey=args.prey or "braitenberg",
                runs=args.runs,
                arena_side=1.0 if args.arena_side is None else args.arena_side,
                iterations=1000 if args.iterations is None else args.iterations,
            )
    except ValueError as e:
        messages.error(str(e), PROG)
        return 2
    except (RuntimeError, OSError) as e:  # rendering without OpenGL, a full disk, ...
        messages.error(checks.one_line(e), PROG)
        return 1
    if args.team is not None:
        first = summary["first_capture"]
        when = f"epoch {first['epoch'] + 1}, iteration {first['iteration'] + 1}" if first else "none"
        print(f"best team of {args.team}: fitness {summary['fitness']:g}, first capture: {when}")
        print(f"video: {mp4} ({summary['frames']} frames), capture frame: {summary['png']}")
        return 0
    print(f"team fitness (iterations with the prey immobilized): {fitness:g}")
    print(f"run directory: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
