"""The fitness of an epoch (SPEC §3): captures, the idle-exclusion penalty and the optional approach term."""

from __future__ import annotations

import numpy as np

from cone_mj.tasks.spec import TaskSpec


class Scorer:
    """Running fitness of B epochs: per-predator score, team score, end of epoch.

    Pursuit: +1 per captured prey per iteration (captured prey stay in play).
    end_on_capture: at the first capture at iteration t (0-based) the epoch ends
    and scores T - t - 1, the iterations remaining. Idle exclusion subtracts 1
    from a predator for each iteration it stayed stationary. The approach term
    (approach_weight > 0, beyond the paper) adds approach_weight x `approach_term`
    (the k-th closest predator's closeness, the capture rule's k) every live
    iteration to the team score; `capture` stays the capture score alone.
    """

    def __init__(self, task: TaskSpec, n_sims: int):
        self.task = task
        self.capture = np.zeros(n_sims)  # capture score (the paper's fitness), shared by the team
        self.approach = np.zeros(n_sims)  # approach term, shared by the team
        self.idle = np.zeros((n_sims, task.n_predators))  # stationary iterations per predator
        self.done = np.zeros(n_sims, dtype=bool)
        self.capture_time = np.full(n_sims, -1)

    def update(
        self, t, captured: np.ndarray, moved: np.ndarray, proximity: np.ndarray | None = None
    ) -> np.ndarray:
        """Score iteration t; returns the per-predator reward (B, n_pred) of this iteration.

        t: the iteration (0-based), or one per epoch (B,) when the epochs are not in step (the vector env).
        proximity (B, n_pred) is needed when the task's approach_weight > 0.
        """
        task, live = self.task, ~self.done
        if task.end_on_capture:
            first = captured.any(axis=1) & live
            gain = np.where(first, np.asarray(task.iterations - t - 1, dtype=float), 0.0)
            self.capture_time[first] = t if np.ndim(t) == 0 else np.asarray(t)[first]
        else:
            gain = np.where(live, captured.sum(axis=1).astype(float), 0.0)
        self.capture += gain
        if task.approach_weight > 0:
            if proximity is None:
                raise ValueError(
                    "the task has approach_weight > 0: pass the predators' proximity to update()"
                )
            near = np.where(
                live, task.approach_weight * approach_term(proximity, task.k, task.approach_rule), 0.0
            )
            self.approach += near
            gain = gain + near
        reward = np.repeat(gain[:, None], task.n_predators, axis=1)
        if task.idle_exclusion:
            still = (moved[:, : task.n_predators] < task.idle_eps) & live[:, None]
            self.idle += still
            reward = reward - still
        if task.end_on_capture:
            self.done |= captured.any(axis=1)
        self.done |= np.asarray(t) + 1 >= task.iterations
        return reward

    def endings(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(terminated, truncated) (B,) after t iterations (scalar or per epoch): an epoch that is done ended
        terminally when a capture ended it before the last iteration (validation tasks 1-2), else at the time
        limit."""
        terminal = self.done & (self.capture_time >= 0) & (np.asarray(t) < self.task.iterations)
        return terminal, self.done & ~terminal

    def restart(self, ids: np.ndarray) -> None:
        """Epochs ids start afresh (the vector env's next episodes); the others go on."""
        self.capture[ids] = self.approach[ids] = 0.0
        self.idle[ids] = 0.0
        self.done[ids] = False
        self.capture_time[ids] = -1

    @property
    def per_predator(self) -> np.ndarray:
        """Fitness of each predator for the epoch so far, (B, n_pred)."""
        team = self.capture + self.approach
        if self.task.idle_exclusion:
            return team[:, None] - self.idle
        return np.repeat(team[:, None], self.task.n_predators, axis=1)


def approach_term(proximity: np.ndarray, k: int, rule: str = "kth") -> np.ndarray:
    """Per simulation, the k-th largest predator closeness to each prey, mean over prey: what k captors need.

    proximity: (B, n_pred) closeness to the nearest prey (read as one prey) or
    (B, n_pred, n_prey) closeness to each prey. Only the k closest predators of
    a prey count, so predators beyond them (blockers, flankers, idlers) are not
    paid to chase; k above the team size takes the farthest predator.
    """
    p = np.asarray(proximity, dtype=np.float64)
    if p.ndim == 2:
        p = p[..., None]
    kth = min(k, p.shape[1]) - 1
    closest = -np.partition(-p, kth, axis=1)  # the k closest first, along axis 1
    if rule == "closest_k":
        return closest[:, : kth + 1].mean(axis=1).mean(axis=-1)
    return closest[:, kth].mean(axis=-1)
