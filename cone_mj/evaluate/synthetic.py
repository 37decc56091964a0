"""A cheap pure-numpy team task with the world evaluator's interface (for tests and docs).

Each predator's genes (CONTROLLER_GENES by default, `genes=PREY_GENES` for the prey's layout) map linearly to
a point in a 2-D "role" space; the team scores sum_r 1 / (1 + distance from role target r to its nearest
predator), with one target per predator, so the best team needs members that cover different targets
(complementary roles). Each iteration's behaviour label is a Gumbel-argmax over gene-driven logits, which
gives real A, N and label counts. Everything an evaluation draws comes from SeedSequence(seeds[i]), team by
team, so a result depends only on (team, seed).
"""

from __future__ import annotations

import functools
import os
import signal

import numpy as np

from cone_mj.core import checks
from cone_mj.core.layout import CONTROLLER_GENES
from cone_mj.evaluate.result import EvalResult
from cone_mj.tasks.behaviour import LABELS


class SyntheticTeamEvaluator:
    """Evaluator of teams (n_teams, n_predators, genes) on the synthetic role-coverage task.

    genes: controller genes per predator (default CONTROLLER_GENES, the predator layout;
    PREY_GENES for the prey's).

    idle_penalty: each predator loses idle_penalty x (its fraction of idle
    iterations), like the world's idle-exclusion penalty. kill_seed: the worker
    evaluating that seed kills itself with SIGKILL; fail_seed: it raises
    (both for the pool tests).
    """

    def __init__(
        self,
        n_predators: int = 3,
        n_epochs: int = 2,
        n_iterations: int = 16,
        task_seed: int = 0,
        radius: float = 1.5,
        noise: float = 0.05,
        idle_penalty: float = 0.0,
        kill_seed: int | None = None,
        fail_seed: int | None = None,
        labels: tuple[str, ...] = LABELS,
        genes: int = CONTROLLER_GENES,
    ):
        self.genes = checks.integer("genes", genes, 1)
        self.n_predators, self.n_epochs, self.n_iterations = (
            int(n_predators),
            int(n_epochs),
            int(n_iterations),
        )
        self.noise, self.idle_penalty, self.labels = float(noise), float(idle_penalty), tuple(labels)
        self.kill_seed, self.fail_seed = kill_seed, fail_seed
        rng = np.random.default_rng(task_seed)
        scale = 1.0 / np.sqrt(self.genes)
        self._w_role = rng.normal(size=(self.genes, 2)) * scale
        self._w_label = rng.normal(size=(self.genes, len(self.labels))) * 2.0 * scale
        start = 0.5 * self._w_role.sum(axis=0)  # where U[0, 1] genomes land on average
        angle = 2 * np.pi * np.arange(self.n_predators) / self.n_predators
        self.targets = start + radius * np.stack([np.cos(angle), np.sin(angle)], axis=1)

    @classmethod
    def factory(cls, **kwargs) -> functools.partial:
        """A picklable factory for EvaluationPool workers."""
        return functools.partial(cls, **kwargs)

    def coverage(self, team: np.ndarray) -> float:
        """Noise-free team score of one team (n_predators, genes); the optimum is n_predators."""
        points = team @ self._w_role
        dist = np.linalg.norm(points[:, None, :] - self.targets[None, :, :], axis=-1).min(axis=0)
        return float(np.sum(1.0 / (1.0 + dist)))

    def _one(self, team: np.ndarray, seed: int):
        if self.kill_seed is not None and seed == int(self.kill_seed):
            os.kill(os.getpid(), signal.SIGKILL)
        if self.fail_seed is not None and seed == int(self.fail_seed):
            raise RuntimeError(f"synthetic failure requested for seed {seed}")
        rng = np.random.default_rng(np.random.SeedSequence(seed))
        n, e, t, n_labels = self.n_predators, self.n_epochs, self.n_iterations, len(self.labels)
        base = self.coverage(team)
        epoch_team = base * (1.0 + self.noise * rng.standard_normal(e))  # (E,)
        logits = team @ self._w_label  # (n, L)
        seq = np.argmax(logits[None, None] + rng.gumbel(size=(e, t, n, n_labels)), axis=-1)  # (E, T, n)
        switches = (seq[:, 1:] != seq[:, :-1]).sum(axis=(0, 1))
        counts = np.stack([(seq == k).sum(axis=(0, 1)) for k in range(n_labels)], axis=-1)  # (n, L)
        idle = (seq == 0).mean(axis=1)  # (E, n): label 0 is idle
        per_epoch = epoch_team[:, None] - self.idle_penalty * idle  # (E, n)
        return per_epoch, switches, counts

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray) -> EvalResult:
        teams = np.asarray(teams, dtype=float)
        seeds = np.asarray(seeds, dtype=np.uint64)
        if teams.ndim != 3 or teams.shape[1:] != (self.n_predators, self.genes):
            raise ValueError(f"teams must be (n_teams, {self.n_predators}, {self.genes}), got {teams.shape}")
        if seeds.shape != (len(teams),):
            raise ValueError(f"seeds must be ({len(teams)},), got {seeds.shape}")
        out = [self._one(team, int(seed)) for team, seed in zip(teams, seeds, strict=True)]
        n, e, n_labels = self.n_predators, self.n_epochs, len(self.labels)
        per_epoch = np.array([o[0] for o in out]).reshape(len(teams), e, n)
        fitness = per_epoch.mean(axis=1)
        return EvalResult(
            fitness=fitness,
            team_fitness=fitness.mean(axis=1),
            epoch_fitness=per_epoch.mean(axis=2),
            switches=np.array([o[1] for o in out], dtype=np.int64).reshape(len(teams), n),
            possible=np.full((len(teams), n), e * (self.n_iterations - 1), dtype=np.int64),
            label_counts=np.array([o[2] for o in out], dtype=np.int64).reshape(len(teams), n, n_labels),
            labels=self.labels,
            iterations=len(teams) * e * self.n_iterations,
        )
