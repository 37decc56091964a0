"""A run's best team with the Setup rebuilt from its config.yaml (`cone_mj.resolve.setup`: the evaluator and
method the run itself used), so the read side replays or scores it in the run's own task and settings."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from cone_mj.analysis.discovery import LoadError
from cone_mj.analysis.run_frames import run_config
from cone_mj.core.checks import one_line
from cone_mj.resolve.config_error import ConfigError
from cone_mj.resolve.config_schema import reference_config
from cone_mj.resolve.setup import setup
from cone_mj.rundir.best_team import read_best_team
from cone_mj.rundir.files import BEST_TEAM, CONFIG


@dataclass
class BestTeam:
    """A run's best team with the run's settings; `setup` rebuilds its Setup so the team can be evaluated."""

    path: Path
    team: np.ndarray  # (n_predators, controller_genes), default 144
    fitness: float
    generation: int
    config: dict

    @property
    def method(self) -> str:
        """The run's method as config.yaml names it (an outside algorithm's own name, not its reference's)."""
        return self.config["method"]["name"]

    @cached_property
    def setup(self):
        """The run's Setup from its config.yaml (`setup.factory()` builds an Evaluator)."""
        return setup_of(self.path, self.config)

    def evaluate(self, seeds):
        """The team's EvalResult on one lifetime per seed, in the run's own task and settings."""
        seeds = np.asarray(seeds, dtype=np.uint64).ravel()
        return self.setup.factory().evaluate(np.repeat(self.team[None], len(seeds), axis=0), seeds)


def setup_of(run_dir: str | Path, config: dict | None = None):
    """A run's Setup rebuilt from its config.yaml (an outside algorithm's run: its reference method's);
    LoadError, one line, when it no longer builds."""
    run_dir = Path(run_dir)
    try:
        return setup(reference_config(dict(run_config(run_dir) if config is None else config)))
    except ConfigError as e:
        raise LoadError(f"{run_dir / CONFIG}: {e}") from None
    except (KeyError, TypeError) as e:  # a key or value no version of cone_mj wrote
        raise LoadError(f"{run_dir / CONFIG} is not a config of this cone_mj version: {e!r}") from None


def best_team(run_dir: str | Path) -> BestTeam:
    """A run's best team (best_team.npz) and settings (config.yaml), ready to evaluate."""
    run_dir = Path(run_dir)
    config = run_config(run_dir)
    path = run_dir / BEST_TEAM
    try:
        team, fitness, generation = read_best_team(run_dir)
    except (OSError, KeyError, ValueError) as e:
        raise LoadError(
            f"{path} is damaged or not a best team of this cone_mj version: {one_line(e)}"
        ) from None
    if team.ndim != 2:
        raise LoadError(f"{path}: team of shape {team.shape} is not allowed: expected (n_predators, genes)")
    return BestTeam(path=run_dir, team=team, fitness=fitness, generation=generation, config=config)
