"""Play epochs of heuristic predators against a prey and keep the trajectory and a top view."""

from __future__ import annotations

import datetime as _dt
import json
from pathlib import Path

import numpy as np

from cone_mj.control import HeuristicPredator
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task


def new_run_dir(root: str | Path, stem: str) -> Path:
    """A fresh run directory root/<time>_<stem>; an existing one is never reused."""
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path(root) / f"{stamp}_{stem}"
    path, k = base, 1
    while path.exists():
        path, k = Path(f"{base}-{k}"), k + 1
    path.mkdir(parents=True)
    return path


def play(team_type: int = 2, seed: int = 0, prey: str = "braitenberg", runs: str | Path = "runs",
         **overrides) -> tuple[Path, float]:
    """One epoch of team type `team_type` with heuristic predators; returns (run dir, team fitness)."""
    task = get_task("pursuit", team_type=team_type, **overrides)  # validates before anything is written
    ev = Evaluator(task, n_epochs=1, prey=prey)
    res = ev.rollout(HeuristicPredator(), [seed], [0], trace=True)
    fitness = float(res.fitness.mean())
    out = new_run_dir(runs, f"play_team{team_type}_seed{seed}")
    tr = {k: v[:, 0] for k, v in res.trace.items()}
    np.savez_compressed(out / "trajectory.npz", names=np.array(ev.world.layout.names), **tr)
    from cone_mj.render import save_top_view

    title = f"team type {team_type}, heuristic predators vs {prey} prey, seed {seed}: fitness {fitness:g}"
    save_top_view(ev.world, tr["qpos"][-1], out / "top.png", trails=tr["pose"][..., :2], title=title)
    summary = {"task": task.name, "seed": seed, "prey": prey, "team_fitness": fitness,
               "iterations": task.iterations, "arena_side": task.world.arena_side,
               "captured_iterations": int(res.team[0])}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return out, fitness
