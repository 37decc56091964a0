"""Tasks: team types 1-10 and validation tasks 1-3 (paper Table 1, Sect. 3.3), and the entry points' families,
by name."""

from cone_mj.tasks import registry
from cone_mj.tasks.fitness import Scorer
from cone_mj.tasks.registry import TEAM_TYPES, get_task
from cone_mj.tasks.spec import TaskSpec

__all__ = ["ALL_TASKS", "TASK_NAMES", "TEAM_TYPES", "Scorer", "TaskSpec", "get_task"]


# ALL_TASKS, TASK_NAMES: read when asked, so an entry point may import cone_mj.tasks
def __getattr__(
    name: str,
):
    if name in ("ALL_TASKS", "TASK_NAMES"):
        return getattr(registry, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
