"""The experiment runner: the `cone-mj` Hydra app, protocols, run directories, exact resume, sweeps.

- `schema`: the structured configs (registered in Hydra's ConfigStore) and their validation;
- `cli`: the command line (`cone-mj`, `python -m cone_mj`);
- `run`: one run (evaluator pool + method + trainer + files);
- `rundir`, `checkpoint`, `metrics`, `progress`: the files of a run directory and the progress bar.
"""

from __future__ import annotations

from cone_mj.experiment.schema import Config, ConfigError, Plan, plan

__all__ = ["Config", "ConfigError", "Plan", "plan"]
