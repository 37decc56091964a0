"""Task names and their constructors: `pursuit` (team types 1-10) and `validation` (1-3)."""

from __future__ import annotations

import dataclasses
import difflib
import numbers

from cone_mj.tasks.spec import TaskSpec
from cone_mj.world.config import WorldConfig

# Paper Table 1: team type -> (predators, prey)
TEAM_TYPES = {t: (t + 1, 1) if t <= 5 else (t - 4, 2) for t in range(1, 11)}
# Sect. 3.3: task id -> (predators, rule, k, end_on_capture)
VALIDATION = {1: (1, "collision", 1, True), 2: (2, "contact_k", 2, True), 3: (3, "immobilized", 3, False)}

_WORLD_KEYS = {f.name for f in dataclasses.fields(WorldConfig)} - {"n_predators", "n_prey"}
_TASK_KEYS = {"iterations", "idle_exclusion", "eps_fraction", "approach_weight"}
OVERRIDES = tuple(sorted(_WORLD_KEYS | _TASK_KEYS))


def _split(overrides: dict) -> tuple[dict, dict]:
    unknown = sorted(set(overrides) - set(OVERRIDES))
    if unknown:
        close = difflib.get_close_matches(unknown[0], OVERRIDES, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ValueError(f"unknown task option {unknown[0]!r}{hint}: allowed are {', '.join(OVERRIDES)}")
    world = {k: v for k, v in overrides.items() if k in _WORLD_KEYS}
    task = {k: v for k, v in overrides.items() if k in _TASK_KEYS}
    return world, task


def _is_int(value) -> bool:
    """An integer that is not a bool (2.0 and True are refused as selectors)."""
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def pursuit(team_type: int, **overrides) -> TaskSpec:
    """Team type 1-10: 2-6 predators, 1 or 2 prey, prey immobilized by k=2."""
    if not _is_int(team_type) or team_type not in TEAM_TYPES:
        raise ValueError(f"team_type={team_type!r} is not allowed: it must be an integer in 1-10")
    n_pred, n_prey = TEAM_TYPES[team_type]
    world, task = _split(overrides)
    cfg = WorldConfig(n_predators=n_pred, n_prey=n_prey, **world)
    return TaskSpec(name=f"pursuit/team_type_{team_type}", world=cfg, rule="immobilized", k=2, **task)


def validation(task_id: int, **overrides) -> TaskSpec:
    """Validation task 1 (collision), 2 (two predators at once), 3 (immobilized by three)."""
    if not _is_int(task_id) or task_id not in VALIDATION:
        raise ValueError(f"task_id={task_id!r} is not allowed: it must be 1, 2 or 3")
    n_pred, rule, k, end = VALIDATION[task_id]
    world, task = _split(overrides)
    cfg = WorldConfig(n_predators=n_pred, n_prey=1, **world)
    return TaskSpec(name=f"validation/task_{task_id}", world=cfg, rule=rule, k=k, end_on_capture=end, **task)


# task name -> (its selector argument, constructor, default selector value)
TASKS = {"pursuit": ("team_type", pursuit, 2), "validation": ("task_id", validation, 1)}
TASK_NAMES = tuple(TASKS)
ALL_TASKS = tuple([("pursuit", {"team_type": t}) for t in TEAM_TYPES] +
                  [("validation", {"task_id": i}) for i in VALIDATION])


def get_task(name: str, *, team_type: int | None = None, task_id: int | None = None, **overrides) -> TaskSpec:
    """The TaskSpec of a registered task name, e.g. get_task("pursuit", team_type=2)."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}: choose one of {', '.join(TASK_NAMES)}")
    selector, make, default = TASKS[name]
    given = {"team_type": team_type, "task_id": task_id}
    for other, value in given.items():
        if other != selector and value is not None:
            raise ValueError(f"{other}={value!r} is not allowed for task {name!r}: use {selector}")
    value = given[selector]
    return make(default if value is None else value, **overrides)
