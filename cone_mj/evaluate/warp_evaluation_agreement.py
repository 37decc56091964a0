"""SPEC §11's agreement checks of eval=warp's evaluations against eval=local's, on any Warp device (tests and
benchmarks/warp_agreement.py): heuristic predators' capture statistics, random teams' fitness ranks, and the
same seed twice on one device.
"""

from __future__ import annotations

import numpy as np

from cone_mj.control import HeuristicPredator
from cone_mj.core.layout import CONTROLLER_GENES
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.evaluate.warp_evaluator import WarpEvaluator
from cone_mj.tasks import get_task


def lab_task(physics: str, iterations: int, *, team_type: int = 2, arena_side: float = 0.8):
    """Lab's pursuit task with its approach term (0.3, closest_k): every team's fitness differs, so the ranks
    of random teams mean something."""
    return get_task(
        "pursuit",
        team_type=team_type,
        physics=physics,
        arena_side=arena_side,
        iterations=iterations,
        approach_weight=0.3,
        approach_rule="closest_k",
    )


def random_teams(task, teams: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """`teams` teams of U[-1, 1] genes (lab's initial range) and one evaluation seed each, from `seed`."""
    rng = np.random.default_rng(seed)
    genomes = rng.uniform(-1, 1, size=(teams, task.n_predators, CONTROLLER_GENES))
    return genomes, rng.integers(0, 2**63, size=teams, dtype=np.uint64)


def capture_statistics(
    team_type: int,
    physics: str,
    *,
    epochs: int = 100,
    iterations: int = 300,
    arena_side: float = 1.0,
    seed: int = 0,
    device: str = "cpu",
    nworld: int | None = None,
) -> dict:
    """Heuristic predators' iterations immobilized per epoch (the paper's capture score) on the CPU and on
    Warp (its device loop; warp_loop_agreement.loop_heuristic_captures adds the host loop).

    The same epochs (starts, controller noise) on both, as benchmarks/capture_agreement.py runs them.
    """
    task = get_task(
        "pursuit", team_type=team_type, physics=physics, arena_side=arena_side, iterations=iterations
    )
    seeds, eps = [seed] * epochs, np.arange(epochs)
    cpu = Evaluator(task, n_epochs=1).rollout(HeuristicPredator(), seeds, eps).capture
    warp = WarpEvaluator(task, n_epochs=1, device=device, nworld=nworld or epochs)
    gpu = warp.rollout(HeuristicPredator(), seeds, eps).capture
    mean_c, mean_g = float(cpu.mean()), float(gpu.mean())
    return {
        "team_type": team_type,
        "physics": physics,
        "epochs": epochs,
        "iterations": iterations,
        "cpu_mean": mean_c,
        "warp_mean": mean_g,
        "relative_difference": (mean_g - mean_c) / mean_c if mean_c else float("nan"),
        "cpu_sem": float(cpu.std(ddof=1) / np.sqrt(epochs)) if epochs > 1 else float("nan"),
        "cpu_epochs_with_capture": float((cpu > 0).mean()),
        "warp_epochs_with_capture": float((gpu > 0).mean()),
        "epochs_identical": int((cpu == gpu).sum()),
        "cpu": cpu.tolist(),
        "warp": gpu.tolist(),
    }


def spearman(a, b) -> float:
    """Spearman's rank correlation (ties take their mean rank)."""

    def ranks(x):
        x = np.asarray(x, dtype=float)
        order = np.argsort(x, kind="stable")
        r = np.empty(len(x))
        r[order] = np.arange(len(x))
        for v in np.unique(x):  # ties: the mean of their ranks
            tie = x == v
            r[tie] = r[tie].mean()
        return r

    ra, rb = ranks(a), ranks(b)
    ra, rb = ra - ra.mean(), rb - rb.mean()
    denom = np.sqrt((ra * ra).sum() * (rb * rb).sum())
    return float((ra * rb).sum() / denom) if denom else float("nan")


def rank_agreement(
    physics: str,
    *,
    teams: int = 64,
    team_type: int = 2,
    n_epochs: int = 2,
    iterations: int = 300,
    arena_side: float = 0.8,
    seed: int = 0,
    device: str = "cpu",
    nworld: int | None = None,
) -> dict:
    """Spearman correlation of random teams' fitness on the CPU and on Warp, lab's task (approach term 0.3).

    Genes U[-1, 1] (lab's initial genes), one evaluation seed per team; the
    approach term makes every team's fitness differ, so the ranks mean something.
    """
    task = lab_task(physics, iterations, team_type=team_type, arena_side=arena_side)
    genomes, seeds = random_teams(task, teams, seed)
    cpu = Evaluator(task, n_epochs=n_epochs).evaluate(genomes, seeds)
    warp = WarpEvaluator(task, n_epochs=n_epochs, device=device, nworld=nworld).evaluate(genomes, seeds)
    return {
        "physics": physics,
        "teams": teams,
        "team_type": team_type,
        "n_epochs": n_epochs,
        "iterations": iterations,
        "arena_side": arena_side,
        "spearman_fitness": spearman(cpu.team_fitness, warp.team_fitness),
        "spearman_capture_fitness": spearman(cpu.capture_fitness, warp.capture_fitness),
        "max_fitness_difference": float(np.abs(cpu.team_fitness - warp.team_fitness).max()),
        "cpu_fitness": cpu.team_fitness.tolist(),
        "warp_fitness": warp.team_fitness.tolist(),
    }


def repeatability(
    physics: str, *, teams: int = 4, iterations: int = 40, device: str = "cpu", seed: int = 3
) -> dict:
    """The same teams and seeds evaluated twice on one device (a fresh evaluator, then the same one again)."""
    task = lab_task(physics, iterations)
    genomes, seeds = random_teams(task, teams, seed)
    first = WarpEvaluator(task, n_epochs=1, device=device)
    runs = [
        first.evaluate(genomes, seeds),
        first.evaluate(genomes, seeds),
        WarpEvaluator(task, n_epochs=1, device=device).evaluate(genomes, seeds),
    ]
    fields = ("fitness", "capture_fitness", "switches", "label_counts")
    same = all(np.array_equal(getattr(runs[0], f), getattr(r, f)) for r in runs[1:] for f in fields)
    return {
        "physics": physics,
        "teams": teams,
        "iterations": iterations,
        "identical": same,
        "fitness": [r.team_fitness.tolist() for r in runs],
    }
