"""The task registry, the only list of task names and their ranges: `pursuit` (team types 1-10, Table 1),
`validation` (tasks 1-3, Sect. 3.3), then the families of the installed packages' `cone_mj.tasks` entry points
(docs/extending.md). Each family names its selector (team_type, task_id or its own): nothing else lists
them."""

from __future__ import annotations

import dataclasses
import difflib
import inspect
import logging
import numbers
from collections.abc import Callable, Iterator, Mapping
from functools import cache

from cone_mj.core import checks, plugins
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world.config import WorldConfig

# Paper Table 1: team type -> (predators, prey)
TEAM_TYPES = {t: (t + 1, 1) if t <= 5 else (t - 4, 2) for t in range(1, 11)}
# Sect. 3.3: task id -> (predators, rule, k, end_on_capture)
VALIDATION = {1: (1, "collision", 1, True), 2: (2, "contact_k", 2, True), 3: (3, "immobilized", 3, False)}

_WORLD_KEYS = {f.name for f in dataclasses.fields(WorldConfig)} - {"n_predators", "n_prey"}
_TASK_KEYS = {"iterations", "idle_exclusion", "eps_fraction", "approach_weight", "approach_rule"}
OPTION_KEYS = tuple(sorted(_WORLD_KEYS | _TASK_KEYS))


def split_overrides(overrides: dict) -> tuple[dict, dict]:
    """A task's options as (WorldConfig's, TaskSpec's); one line naming the closest option for an unknown
    one."""
    unknown = sorted(set(overrides) - set(OPTION_KEYS))
    if unknown:
        close = difflib.get_close_matches(unknown[0], OPTION_KEYS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise checks.CheckError(
            unknown[0],
            overrides[unknown[0]],
            f"allowed are {', '.join(OPTION_KEYS)}",
            f"unknown task option {unknown[0]!r}{hint}: allowed are {', '.join(OPTION_KEYS)}",
        )
    world = {k: v for k, v in overrides.items() if k in _WORLD_KEYS}
    task = {k: v for k, v in overrides.items() if k in _TASK_KEYS}
    return world, task


def pursuit(team_type: int, **overrides) -> TaskSpec:
    """Team type 1-10: 2-6 predators, 1 or 2 prey, prey immobilized by k=2."""
    TASKS["pursuit"].check(team_type)
    n_pred, n_prey = TEAM_TYPES[team_type]
    world, task = split_overrides(overrides)
    cfg = WorldConfig(n_predators=n_pred, n_prey=n_prey, **world)
    return TaskSpec(name=f"pursuit/team_type_{team_type}", world=cfg, rule="immobilized", k=2, **task)


def validation(task_id: int, **overrides) -> TaskSpec:
    """Validation task 1 (collision), 2 (two predators at once), 3 (immobilized by three)."""
    TASKS["validation"].check(task_id)
    n_pred, rule, k, end = VALIDATION[task_id]
    world, task = split_overrides(overrides)
    cfg = WorldConfig(n_predators=n_pred, n_prey=1, **world)
    return TaskSpec(name=f"validation/task_{task_id}", world=cfg, rule=rule, k=k, end_on_capture=end, **task)


@dataclasses.dataclass(frozen=True)
class TaskFamily:
    """A task name: the argument that selects one of its tasks, the values it takes, its default and
    constructor."""

    name: str
    selector: str  # team_type | task_id | a family's own
    choices: tuple[int, ...]
    default: int
    make: Callable[..., TaskSpec]
    short: str | None = None  # the run directories' tag is short + value (team2, val1); default the name

    def tag(self, value) -> str:
        """The short task name of run directories: team2, val1 (the family's name alone without a value)."""
        return self.name if value is None else f"{self.short or self.name}{value}"

    @property
    def range_text(self) -> str:
        return f"{min(self.choices)}-{max(self.choices)}"

    def check(self, value, key: str | None = None) -> int:
        """`value` when it selects a task of this family; one line naming `key` (default the selector)
        otherwise."""
        key = key or self.selector
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value not in self.choices:
            few = len(self.choices) <= 3
            listed = f": {', '.join(map(str, self.choices[:-1]))} or {self.choices[-1]}" if few else ""
            raise checks.CheckError(key, value, f"it must be an integer in {self.range_text}{listed}")
        return value


_BUILTIN = (
    TaskFamily("pursuit", "team_type", tuple(TEAM_TYPES), 2, pursuit, short="team"),
    TaskFamily("validation", "task_id", tuple(VALIDATION), 1, validation, short="val"),
)
ENTRY_POINTS = (
    "cone_mj.tasks"  # the entry-point group of task families from other packages (docs/extending.md)
)
_log = logging.getLogger(__name__)


def _outside() -> Iterator[tuple[str, TaskFamily]]:
    """(entry point, family) for each TaskFamily a `cone_mj.tasks` entry point names (a TaskFamily or a module
    defining some); a broken one is one logged line naming it and its distribution, and is skipped."""
    for where, obj in plugins.entry_points(ENTRY_POINTS, _log):
        found = (
            [v for v in vars(obj).values() if isinstance(v, TaskFamily)]
            if inspect.ismodule(obj)
            else [obj]
            if isinstance(obj, TaskFamily)
            else []
        )
        if not found:
            _log.warning("%s is skipped: it names neither a TaskFamily nor a module defining one", where)
        yield from ((where, f) for f in found)


@cache
def tasks() -> dict[str, TaskFamily]:
    """name -> TaskFamily: the built-in families, then the entry points' in name order."""
    out = {f.name: f for f in _BUILTIN}
    for where, family in sorted(_outside(), key=lambda wf: wf[1].name):
        if family.name != family.name.lower() or not family.selector.isidentifier():
            _log.warning(
                "%s is skipped: task %r needs a lower-case name and a selector that is a Python name "
                "(got %r)",
                where,
                family.name,
                family.selector,
            )
        elif family.name in out and out[family.name] is not family:
            _log.warning("%s is skipped: task name %r is taken", where, family.name)
        elif family.default not in family.choices:
            _log.warning(
                "%s is skipped: task %r's default %r is not one of its choices",
                where,
                family.name,
                family.default,
            )
        else:
            out[family.name] = family
    return out


class _Tasks(Mapping):
    """TASKS: the registry as a mapping, read when first used (so an entry point may import this module)."""

    def __getitem__(self, name: str) -> TaskFamily:
        return tasks()[name]

    def __iter__(self):
        return iter(tasks())

    def __len__(self) -> int:
        return len(tasks())


TASKS: Mapping[str, TaskFamily] = _Tasks()


def selectors() -> tuple[str, ...]:
    """Every family's selector, the built-ins' first (team_type, task_id): the only list of them."""
    return tuple(dict.fromkeys(f.selector for f in TASKS.values()))


def all_tasks() -> tuple[tuple[str, dict], ...]:
    """(name, {selector: value}) of every task of every family."""
    return tuple((f.name, {f.selector: v}) for f in TASKS.values() for v in f.choices)


def __getattr__(name: str):  # TASK_NAMES, ALL_TASKS and SELECTORS, with the entry points' families
    lists = {"TASK_NAMES": lambda: tuple(TASKS), "ALL_TASKS": all_tasks, "SELECTORS": selectors}
    if name in lists:
        return lists[name]()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def split_selectors(kwargs: dict) -> tuple[dict, dict]:
    """Keyword arguments as ({selector: value} of those given, the rest: the task's options)."""
    names = selectors()
    return (
        {k: v for k, v in kwargs.items() if k in names and v is not None},
        {k: v for k, v in kwargs.items() if k not in names},
    )


def get_task(name: str, **kwargs) -> TaskSpec:
    """The TaskSpec of a registered task name and its selector (the family's default when not given), e.g.
    get_task("pursuit", team_type=2), get_task("validation", task_id=3); the rest are the task's options."""
    if name not in TASKS:
        names = ", ".join(TASKS)
        raise checks.CheckError(
            "task", name, f"choose one of {names}", f"unknown task {name!r}: choose one of {names}"
        )
    family = TASKS[name]
    given, overrides = split_selectors(kwargs)
    for other, value in given.items():
        if other != family.selector:
            raise checks.CheckError(
                other,
                value,
                f"use {family.selector}",
                f"{other}={value!r} is not allowed for task {name!r}: use {family.selector}",
            )
    return family.make(given.get(family.selector, family.default), **overrides)
