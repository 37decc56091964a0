"""The task registry, the only list of task names and their ranges: `pursuit` (team types 1-10, Table 1)
and `validation` (tasks 1-3, Sect. 3.3)."""

from __future__ import annotations

import dataclasses
import difflib
import numbers
from collections.abc import Callable

from cone_mj.core import checks
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world.config import WorldConfig

# Paper Table 1: team type -> (predators, prey)
TEAM_TYPES = {t: (t + 1, 1) if t <= 5 else (t - 4, 2) for t in range(1, 11)}
# Sect. 3.3: task id -> (predators, rule, k, end_on_capture)
VALIDATION = {1: (1, "collision", 1, True), 2: (2, "contact_k", 2, True), 3: (3, "immobilized", 3, False)}

_WORLD_KEYS = {f.name for f in dataclasses.fields(WorldConfig)} - {"n_predators", "n_prey"}
_TASK_KEYS = {"iterations", "idle_exclusion", "eps_fraction", "approach_weight", "approach_rule"}
OVERRIDES = tuple(sorted(_WORLD_KEYS | _TASK_KEYS))


def _split(overrides: dict) -> tuple[dict, dict]:
    unknown = sorted(set(overrides) - set(OVERRIDES))
    if unknown:
        close = difflib.get_close_matches(unknown[0], OVERRIDES, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise checks.CheckError(unknown[0], overrides[unknown[0]], f"allowed are {', '.join(OVERRIDES)}",
                                f"unknown task option {unknown[0]!r}{hint}: allowed are {', '.join(OVERRIDES)}")
    world = {k: v for k, v in overrides.items() if k in _WORLD_KEYS}
    task = {k: v for k, v in overrides.items() if k in _TASK_KEYS}
    return world, task


def pursuit(team_type: int, **overrides) -> TaskSpec:
    """Team type 1-10: 2-6 predators, 1 or 2 prey, prey immobilized by k=2."""
    TASKS["pursuit"].check(team_type)
    n_pred, n_prey = TEAM_TYPES[team_type]
    world, task = _split(overrides)
    cfg = WorldConfig(n_predators=n_pred, n_prey=n_prey, **world)
    return TaskSpec(name=f"pursuit/team_type_{team_type}", world=cfg, rule="immobilized", k=2, **task)


def validation(task_id: int, **overrides) -> TaskSpec:
    """Validation task 1 (collision), 2 (two predators at once), 3 (immobilized by three)."""
    TASKS["validation"].check(task_id)
    n_pred, rule, k, end = VALIDATION[task_id]
    world, task = _split(overrides)
    cfg = WorldConfig(n_predators=n_pred, n_prey=1, **world)
    return TaskSpec(name=f"validation/task_{task_id}", world=cfg, rule=rule, k=k, end_on_capture=end, **task)


@dataclasses.dataclass(frozen=True)
class TaskFamily:
    """A task name: the argument that selects one of its tasks, the values it takes, its default and constructor."""

    name: str
    selector: str  # team_type | task_id
    choices: tuple[int, ...]
    default: int
    make: Callable[..., TaskSpec]

    @property
    def range_text(self) -> str:
        return f"{min(self.choices)}-{max(self.choices)}"

    def check(self, value, key: str | None = None) -> int:
        """`value` when it selects a task of this family; one line naming `key` (default the selector) otherwise."""
        key = key or self.selector
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value not in self.choices:
            few = len(self.choices) <= 3
            listed = f": {', '.join(map(str, self.choices[:-1]))} or {self.choices[-1]}" if few else ""
            raise checks.CheckError(key, value, f"it must be an integer in {self.range_text}{listed}")
        return value


TASKS = {
    "pursuit": TaskFamily("pursuit", "team_type", tuple(TEAM_TYPES), 2, pursuit),
    "validation": TaskFamily("validation", "task_id", tuple(VALIDATION), 1, validation),
}
TASK_NAMES = tuple(TASKS)
ALL_TASKS = tuple([("pursuit", {"team_type": t}) for t in TEAM_TYPES] +
                  [("validation", {"task_id": i}) for i in VALIDATION])


def get_task(name: str, *, team_type: int | None = None, task_id: int | None = None, **overrides) -> TaskSpec:
    """The TaskSpec of a registered task name, e.g. get_task("pursuit", team_type=2)."""
    if name not in TASKS:
        raise checks.CheckError("task", name, f"choose one of {', '.join(TASK_NAMES)}",
                                f"unknown task {name!r}: choose one of {', '.join(TASK_NAMES)}")
    family = TASKS[name]
    given = {"team_type": team_type, "task_id": task_id}
    for other, value in given.items():
        if other != family.selector and value is not None:
            raise checks.CheckError(other, value, f"use {family.selector}",
                                    f"{other}={value!r} is not allowed for task {name!r}: use {family.selector}")
    value = given[family.selector]
    return family.make(family.default if value is None else value, **overrides)
