"""The behavioural lesion of Sect. 4.8 (Table 4): a team re-run with its predators' flanker and knocker
behaviour replaced by the heuristic controller while the role labeller detects it, online, per iteration."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cone_mj.analysis.roles import ROLES, RoleLabeller

LESIONED = ("flanker", "knocker")  # the Role-Switcher behaviours the paper removes


class LesionedTeam:
    """A batched policy: `team`'s commands, but `substitute`'s for each predator in an iteration whose
    detected role is lesioned (and for `hold` iterations after). Both policies run every iteration, so the
    team's recurrent state and the substitute's memory stay current; `log` keeps (roles, switched) per
    iteration."""

    def __init__(self, team, substitute, labeller, lesioned=LESIONED, hold: int = 0):
        unknown = [r for r in lesioned if r not in labeller.labels]
        if unknown:
            raise ValueError(
                f"lesioned roles {unknown} are not allowed: choose from {', '.join(labeller.labels)}"
            )
        self.team, self.substitute, self.labeller, self.hold = team, substitute, labeller, int(hold)
        self.lesioned = np.array([labeller.labels.index(r) for r in lesioned])
        self.left = None  # iterations each predator stays switched
        self.log: list[tuple[np.ndarray, np.ndarray]] = []

    def reset(self, seeds) -> None:
        self.team.reset(seeds)
        self.substitute.reset(seeds)
        self.left, self.log = None, []

    def act(self, obs, t: int) -> np.ndarray:
        own, other = self.team.act(obs, t), self.substitute.act(obs, t)
        roles = self.labeller.classify_obs(obs)
        detected = np.isin(roles, self.lesioned)
        if self.left is None:
            self.left = np.zeros(detected.shape, dtype=int)
        self.left = np.where(detected, self.hold + 1, self.left)
        switched = self.left > 0
        self.left = np.maximum(self.left - 1, 0)
        self.log.append((roles, switched))
        return np.where(switched[..., None], other, own)


def lesioned_controller(hold: int = 0, lesioned=LESIONED):
    """A replay controller factory (cone_mj.analysis.video.replay): the team's net lesioned, the heuristic
    standing in; the policies it made are kept in its `made` list (their logs)."""
    from cone_mj.control import HeuristicPredator

    def make(net, evaluator):
        labeller = RoleLabeller.for_world(evaluator.world.cfg)
        make.made.append(LesionedTeam(net, HeuristicPredator(), labeller, lesioned, hold))
        return make.made[-1]

    make.made = []
    return make


def lesion_run(run_dir, lifetimes: int | None = None, hold: int = 0, iterations: int | None = None) -> dict:
    """A run's best team on its held-out lifetimes, unlesioned and lesioned: capture fitness (iterations with
    the prey immobilized, the paper's fitness) of each, the percentage, and the share of predator-iterations
    switched."""
    from cone_mj.analysis.video import load_best_team, replay
    from cone_mj.core.seeds import TEST_LIFETIMES, heldout_seeds

    best = load_best_team(run_dir)
    seeds = heldout_seeds(best.setup.seed, lifetimes or TEST_LIFETIMES)
    epochs = best.setup.factory.n_epochs
    _, plain = replay(best, seeds, epochs, iterations)
    make = lesioned_controller(hold)
    _, lesioned = replay(best, seeds, epochs, iterations, make)
    switched = np.stack([s for _, s in make.made[-1].log])
    unl, les = float(plain.capture.mean()), float(lesioned.capture.mean())
    return {
        "method": best.method,
        "task": best.setup.task.name,
        "run": best.run_dir.name,
        "unlesioned": unl,
        "lesioned": les,
        "percent": 100 * les / unl if unl > 0 else float("nan"),
        "switched": float(switched.mean()),
        "lifetimes": len(seeds),
    }


def lesion_table(run_dirs, lifetimes: int | None = None, hold: int = 0, iterations: int | None = None):
    """Table 4: a pandas frame (method, run, unlesioned, lesioned, percent, task, switched, lifetimes), a row
    per run; percent is NaN when the unlesioned team never captures."""
    import pandas as pd

    rows = [lesion_run(Path(d), lifetimes, hold, iterations) for d in run_dirs]
    columns = ["method", "run", "unlesioned", "lesioned", "percent", "task", "switched", "lifetimes"]
    return pd.DataFrame(rows, columns=columns)


__all__ = ["LESIONED", "ROLES", "LesionedTeam", "lesion_run", "lesion_table", "lesioned_controller"]
