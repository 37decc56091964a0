"""Tasks: team types 1-10 and validation tasks 1-3 (paper Table 1, Sect. 3.3), by name."""

from cone_mj.tasks.fitness import Scorer
from cone_mj.tasks.registry import ALL_TASKS, TASK_NAMES, TEAM_TYPES, get_task
from cone_mj.tasks.spec import TaskSpec

__all__ = ["ALL_TASKS", "TASK_NAMES", "TEAM_TYPES", "Scorer", "TaskSpec", "get_task"]
