"""The experiment runner: the `cone-mj` Hydra app, protocols, run directories, exact resume, sweeps.

- `schema`: the structured configs (registered in Hydra's ConfigStore);
- `plan`: a composed config checked (through the owners of its values) and resolved into a `Plan`;
- `pools`: the evaluation pools (their checks, their construction);
- `groups`: the config groups and the registries they mirror; `callbacks`: the Hydra callback that plans jobs;
  `job`: the task function, which runs the job's Plan;
- `cli`: the command line (`cone-mj`, `python -m cone_mj`);
- `run`: one run (evaluator pool + method + trainer + files);
- `summary`: the held-out test and summary.json (the run directory itself: `cone_mj.rundir`; the progress
  bar: `cone_mj.core.progress`).
"""

from __future__ import annotations

from cone_mj.experiment.plan import ConfigError, Plan, plan
from cone_mj.resolve.config_schema import Config

__all__ = ["Config", "ConfigError", "Plan", "plan"]
