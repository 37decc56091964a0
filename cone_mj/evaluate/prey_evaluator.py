"""Evaluator for prey evolution (paper Sect. 3.5.1): evolved prey nets against heuristic predators.

Same interface as Evaluator, with the prey as the single evolving agent:
teams are prey genomes (n_teams, 1, PREY_GENES) and fitness = iterations of the epoch
in which the prey was free (not captured), averaged over epochs.
"""

from __future__ import annotations

import numpy as np

from cone_mj.control import HeuristicPredator
from cone_mj.control.nets import PREY_GENES, PreyNet
from cone_mj.evaluate.result import EvalResult
from cone_mj.evaluate.rollout import run_epochs
from cone_mj.tasks.behaviour import LABELS
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world.world import World


class PreyEvaluator:
    """Rolls out batches of prey genomes against heuristic predators on a one-prey task."""

    n_predators = 1  # one evolving agent per "team": the prey

    def __init__(self, task: TaskSpec, *, n_epochs: int = 10, nthread: int = 1, max_sims: int = 2048):
        if task.n_prey != 1:
            raise ValueError(f"prey evolution needs a one-prey task, got {task.name} with {task.n_prey} prey")
        self.task, self.n_epochs = task, n_epochs
        self.world = World(task.world)
        self.nthread, self.max_sims = nthread, max_sims

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult:
        teams = np.asarray(teams, dtype=np.float64)
        if teams.ndim != 3 or teams.shape[1:] != (1, PREY_GENES):
            raise ValueError(
                f"prey genomes of shape {teams.shape} are not allowed: expected (n, 1, {PREY_GENES})"
            )
        seeds = np.asarray(seeds, dtype=np.uint64).ravel()
        n, n_ep, T = len(teams), self.n_epochs, self.task.iterations
        team_idx, epoch_idx = np.repeat(np.arange(n), n_ep), np.tile(np.arange(n_ep), n)
        free, iters = [], 0
        for lo in range(0, len(team_idx), self.max_sims):
            sl = slice(lo, lo + self.max_sims)
            prey = PreyNet.from_genomes(teams[team_idx[sl], 0])
            res = run_epochs(
                self.world,
                self.task,
                HeuristicPredator(),
                prey,
                seeds[team_idx[sl]],
                epoch_idx[sl],
                nthread=self.nthread,
            )
            free.append(T - res.capture)
            iters += res.iterations
        per_epoch = np.concatenate(free).reshape(n, n_ep)
        zeros = np.zeros((n, 1), dtype=np.int64)
        counts = np.zeros((n, 1, len(LABELS)), dtype=np.int64)
        counts[..., 1] = n_ep * T  # the prey's behaviour is not labelled: one label, S = 0
        return EvalResult(
            fitness=per_epoch.mean(axis=1, keepdims=True),
            team_fitness=per_epoch.mean(axis=1),
            epoch_fitness=per_epoch,
            switches=zeros,
            possible=zeros + n_ep * (T - 1),
            label_counts=counts,
            iterations=iters,
        )
