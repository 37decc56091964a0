"""The fast evaluator: teams x epochs rolled out together on mujoco.batch.

It shares the world, sensor, capture and scoring code with the dm_control
environment and only skips dm_control's per-step overhead.
"""

from __future__ import annotations

import numpy as np

from cone_mj.control import PredatorNet
from cone_mj.control.prey import make_prey
from cone_mj.core import checks
from cone_mj.core.layout import CONTROLLER_GENES
from cone_mj.evaluate.result import EvalResult
from cone_mj.evaluate.rollout import EpochResults, run_epochs
from cone_mj.tasks.behaviour import make_labeller
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world.world import World


class Evaluator:
    """Evaluates batches of predator teams on a task; one evaluation = one lifetime of n_epochs."""

    def __init__(
        self,
        task: TaskSpec,
        *,
        n_epochs: int = 10,
        prey=None,
        nthread: int = 1,
        max_sims: int = 2048,
        labeller=None,
    ):
        checks.integer("n_epochs", n_epochs, 1)
        self.task, self.n_epochs = task, n_epochs
        self.world = World(task.world)
        self.prey = make_prey(prey)
        self.labeller = None if labeller is None else make_labeller(labeller)  # None: run_epochs' default
        self.nthread, self.max_sims = nthread, max_sims

    @property
    def n_predators(self) -> int:
        return self.task.n_predators

    def rollout(self, predators, seeds, epochs, *, trace: bool = False) -> EpochResults:
        """Epoch epochs[b] of evaluation seed seeds[b] for each b, with any batched predator policy."""
        return run_epochs(
            self.world,
            self.task,
            predators,
            self.prey,
            np.asarray(seeds, np.uint64),
            np.asarray(epochs),
            trace=trace,
            nthread=self.nthread,
            labeller=self.labeller,
        )

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult:
        """Fitness and behaviour summaries of teams (n_teams, n_predators, CONTROLLER_GENES), one seed
        each."""
        teams = np.asarray(teams, dtype=np.float64)
        seeds = np.asarray(seeds, dtype=np.uint64).ravel()
        if teams.ndim != 3 or teams.shape[1] != self.n_predators:
            raise ValueError(
                f"teams of shape {teams.shape} are not allowed: "
                f"expected (n_teams, {self.n_predators}, {CONTROLLER_GENES})"
            )
        if len(seeds) != len(teams):
            raise ValueError(f"{len(seeds)} seeds for {len(teams)} teams: give one seed per team")
        return self.evaluate_controllers(lambda team_idx: PredatorNet(teams[team_idx]), seeds)

    def evaluate_controllers(self, controllers, seeds: np.ndarray) -> EvalResult:
        """One lifetime per seed of any batched predator controller: `controllers(team_idx)` drives a batch
        of simulations, team_idx[b] the lifetime simulation b belongs to (a team's nets, a shared policy)."""
        seeds = np.asarray(seeds, dtype=np.uint64).ravel()
        n_teams, n_ep = len(seeds), self.n_epochs
        team_idx = np.repeat(np.arange(n_teams), n_ep)
        epoch_idx = np.tile(np.arange(n_ep), n_teams)
        parts = []
        for sl in self._chunks(len(team_idx)):
            parts.append(self.rollout(controllers(team_idx[sl]), seeds[team_idx[sl]], epoch_idx[sl]))
        return self._summarise(parts, n_teams)

    def _chunks(self, n_sims: int) -> list[slice]:
        """The batches one evaluate call rolls out: max_sims epochs each (results do not depend on the
        cut)."""
        return [slice(lo, lo + self.max_sims) for lo in range(0, n_sims, self.max_sims)]

    def _summarise(self, parts: list[EpochResults], n_teams: int) -> EvalResult:
        n_ep, npred = self.n_epochs, self.n_predators
        cat = {
            f: np.concatenate([getattr(p, f) for p in parts])
            for f in ("fitness", "switches", "possible", "label_counts", "capture")
        }
        fit = cat["fitness"].reshape(n_teams, n_ep, npred)
        extra = {"labels": tuple(self.labeller.labels)} if self.labeller else {}
        return EvalResult(
            fitness=fit.mean(axis=1),
            team_fitness=fit.mean(axis=(1, 2)),
            epoch_fitness=fit.mean(axis=2),
            switches=cat["switches"].reshape(n_teams, n_ep, npred).sum(axis=1),
            possible=cat["possible"].reshape(n_teams, n_ep, npred).sum(axis=1),
            label_counts=cat["label_counts"].reshape(n_teams, n_ep, npred, -1).sum(axis=1),
            iterations=int(sum(p.iterations for p in parts)),
            capture_fitness=cat["capture"].reshape(n_teams, n_ep).mean(axis=1),
            **extra,
        )
