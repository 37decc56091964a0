"""The end of a run: the held-out test of its best team, summary.json (written whole, then again with the
figures it drew), and the lines printed at the end."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from cone_mj import rundir
from cone_mj.core import versions
from cone_mj.core.progress import duration
from cone_mj.core.seeds import TEST_LIFETIMES, heldout_seeds
from cone_mj.experiment import run_figures
from cone_mj.experiment.plan import Plan
from cone_mj.experiment.pool_choice import POOLS
from cone_mj.rundir import best_team, metrics


def heldout_test(plan: Plan, method) -> dict | None:
    """The run's best team on TEST_LIFETIMES held-out lifetimes (in this process): fitness and capture
    fitness."""
    st = method.state
    return None if st.run_best_fitness is None else team_test(plan, st.run_best_team)


def team_test(plan: Plan, team) -> dict:
    """One team (n_predators, genes) on the run's TEST_LIFETIMES held-out lifetimes: summary.json's `test`."""
    evaluator = plan.factory()
    seeds = heldout_seeds(plan.seed)
    teams = np.repeat(np.asarray(team, dtype=float)[None], len(seeds), axis=0)
    return held_out_fields(evaluator.evaluate(teams, seeds))


def held_out_fields(result) -> dict:
    """summary.json's `test` of an EvalResult of one team per held-out lifetime: fitness and capture
    fitness (each lifetime's, in the order of its seeds)."""
    capture = np.asarray(result.capture_fitness, dtype=float)
    return {
        "lifetimes": len(capture),
        "fitness": float(np.mean(result.team_fitness)),
        "capture_fitness": float(capture.mean()),
        "capture_fitness_sd": float(capture.std()),
        "lifetimes_with_capture": int(np.count_nonzero(capture > 0)),
        "capture_per_lifetime": [float(v) for v in capture],
    }


def finish(plan: Plan, run_dir: Path, method, elapsed: float, segments: int) -> dict:
    """Write best_team.npz and summary.json (with the held-out test of the best team), then draw the run's
    figures (`render`, unless render=false) and record them in summary.json; return the summary."""
    best_team.write_best_team(run_dir, plan, method)
    rows = metrics.read(run_dir / rundir.METRICS) if (run_dir / rundir.METRICS).exists() else []
    best = [float(r["best_fitness"]) for r in rows]
    mean_capture = [float(r["mean_capture_fitness"]) for r in rows]
    st, p = method.state, method.params
    spec = plan.task
    summary = {
        "method": plan.method,
        "task": plan.task.name,
        "protocol": plan.config["protocol"]["name"],
        "prey": plan.config["prey"]["file"] or plan.config["prey"]["name"],
        "seed": plan.seed,
        "idle_exclusion": bool(spec.idle_exclusion),
        "approach_weight": float(spec.approach_weight),
        "approach_rule": spec.approach_rule,
        "physics": spec.world.physics,
        "population_size": p.population_size,
        "n_predators": p.n_predators,
        "generations": plan.generations,
        "generations_done": st.generation,
        "complete": st.generation >= plan.generations,
        # the run's best team: the generation's candidate with the best score on the validation lifetimes
        "best_fitness": None if st.run_best_fitness is None else float(st.run_best_fitness),
        "best_generation": int(st.run_best_generation),
        "best_chosen_by": f"validation on {p.validation_lifetimes} lifetimes"
        if p.validation_lifetimes
        else "the generation's own score",
        "first_best_fitness": best[0] if best else None,
        "last_best_fitness": best[-1] if best else None,
        "max_capture_fitness": max((float(r["max_capture_fitness"]) for r in rows), default=None),
        "first_mean_capture_fitness": mean_capture[0] if rows else None,
        "last_mean_capture_fitness": mean_capture[-1] if rows else None,
        "test": heldout_test(plan, method),
        "evaluations": int(st.total_evaluations),
        "evaluations_per_generation": int(p.evaluations_per_generation),  # the same budget for every method
        "validation_evaluations": int(sum(int(r.get("validation_evaluations") or 0) for r in rows)),
        "iterations": int(sum(int(r["iterations"]) for r in rows)),
        "wall_seconds": float(elapsed),
        "segments": int(segments),
        "run_dir": str(run_dir),
        "versions": versions.recorded(POOLS[plan.pool].packages),
        "files": [
            rundir.CONFIG,
            rundir.VERSIONS,
            rundir.METRICS,
            rundir.BEST_TEAM,
            rundir.SUMMARY,
            rundir.CHECKPOINT + "/",
        ],
        "render": None,  # render=false, or not drawn yet
    }
    _write_summary(run_dir, summary)
    if plan.render:  # only now: whatever happens while drawing, the run above is complete
        summary["render"] = run_figures.render(plan, run_dir, summary, heldout_seeds(plan.seed))
        summary["files"] += [summary["render"][k] for k in ("curves", "video", "png") if summary["render"][k]]
        try:
            _write_summary(run_dir, summary)
        except OSError as e:  # the summary written above stays, whole
            run_figures.warn(f"{rundir.SUMMARY} does not record the figures", e)
    return summary


def _write_summary(run_dir: Path, summary: dict) -> None:
    rundir.atomic_write(run_dir / rundir.SUMMARY, (json.dumps(summary, indent=2) + "\n").encode())


def format_summary(summary: dict) -> str:
    """The lines printed at the end of a run."""
    lines = [
        f"{summary['method']} on {summary['task']}, protocol {summary['protocol']}, {summary['prey']} prey, "
        f"seed {summary['seed']}: {summary['generations_done']}/{summary['generations']} generations, "
        f"{summary['evaluations']} evaluations in {duration(summary['wall_seconds'])}",
    ]
    if summary["best_fitness"] is not None:
        lines.append(
            f"best fitness {summary['best_fitness']:.4g} (generation {summary['best_generation']}); "
            f"generation best: first {summary['first_best_fitness']:.4g}, last "
            f"{summary['last_best_fitness']:.4g}"
        )
    test = summary.get("test")
    if test is not None:
        lines.append(
            f"best team on {test['lifetimes']} held-out lifetimes: fitness {test['fitness']:.4g}, "
            f"capture fitness (iterations immobilized, the paper's) {test['capture_fitness']:.4g} "
            f"+- {test['capture_fitness_sd']:.3g}, captures in "
            f"{test['lifetimes_with_capture']}/{test['lifetimes']}"
        )
    line = run_figures.figures_line(summary, TEST_LIFETIMES)
    if line:
        lines.append(line)
    lines.append(f"run directory: {summary['run_dir']}")
    return "\n".join(lines)
