"""What a config sets for its evaluations: the task (its family's selector, the world and task options, the
physics), the prey and the epochs, as one `EvaluatorFactory`, each value checked by its owner (the task
registry, the prey's loader, WorldConfig/TaskSpec) and refused under the config key that set it. Also the
task's short tag that names run directories."""

from __future__ import annotations

from cone_mj.core import checks
from cone_mj.core.checks import one_line
from cone_mj.resolve.config_error import ConfigError, check

# task options that other config entries own, and the key that owns each
OWNED_TASK_OPTIONS = {
    "arena_side": "protocol.arena_side",
    "iterations": "protocol.iterations",
    "idle_exclusion": "idle_exclusion",
    "approach_weight": "protocol.approach_weight",
    "approach_rule": "protocol.approach_rule",
}


def _task_error(e: checks.CheckError, selector: str, options: dict, owners: dict) -> ConfigError:
    """An owner's error on a task or world value, under the config key that set it."""
    from cone_mj.tasks.registry import selectors

    keys = {
        **{s: f"task.{s}" for s in (selector, *selectors())},
        **OWNED_TASK_OPTIONS,
        **{k: f"task.options.{k}" for k in options},
        **owners,
    }
    key = keys.get(e.name)
    return ConfigError(str(e.renamed(key)) if key else str(e))


def idle_exclusion(data: dict) -> bool:
    """The run's idle exclusion: the top-level key, else the protocol's."""
    return data["protocol"]["idle_exclusion"] if data["idle_exclusion"] is None else data["idle_exclusion"]


def physics(config: dict) -> tuple[str, str]:
    """The run's physics and the key that sets it: task.options.physics wins over protocol.physics (wheels in
    a config written before protocol.physics existed); the planner and the read side both read it here."""
    options = config["task"].get("options") or {}
    if "physics" in options:
        return options["physics"], "task.options.physics"
    return config["protocol"].get("physics", "wheels"), "protocol.physics"


def task_options(data: dict) -> tuple[dict, dict]:
    """task.options with the run's physics, and the config key of each option an owner may refuse."""
    options = {k: v for k, v in dict(data["task"]["options"]).items() if k != "physics"}
    for key, owner in OWNED_TASK_OPTIONS.items():
        if key in options:
            raise ConfigError(f"task.options.{key} is not allowed: set {owner}= instead")
    options["physics"], owner = physics(data)
    return options, {"physics": owner}


def task_selector(t: dict, family) -> dict:
    """The argument selecting the family's task: task.<its selector> (team_type, task_id, an entry point's
    own; its default in a config without the key); every other family's selector must be null."""
    from cone_mj.tasks.registry import selectors

    for other in selectors():
        if other != family.selector and t.get(other) is not None:
            raise ConfigError(
                f"task.{other}={t[other]!r} is not allowed for task={t['name']}: use task.{family.selector}"
            )
    return {family.selector: t[family.selector]} if family.selector in t else {}


def task_tag(task) -> str:
    """Short task name for run directories (team2, val1, ...): the family's short name and the value of its
    own selector key in `task` (a config's task node); the name alone without one."""
    from cone_mj.tasks.registry import TASKS

    name = task["name"]
    if name not in TASKS:
        return str(name)
    family = TASKS[name]
    return family.tag(task.get(family.selector))


def checked_prey(prey: dict) -> str:
    """The prey's name or weights file, checked by its loader."""
    from cone_mj.control.prey import PREY_POLICIES, make_prey

    check("prey.name", checks.choice, prey["name"], PREY_POLICIES)
    if prey["file"] is not None and not str(prey["file"]).endswith(".npz"):
        raise ConfigError(f"prey.file={prey['file']!r} is not allowed: it must be an .npz of prey weights")
    prey_arg = prey["file"] if prey["file"] is not None else prey["name"]
    try:
        make_prey(prey_arg)
    except (ValueError, OSError, KeyError) as e:
        raise ConfigError(f"prey: {one_line(e)}") from None
    return str(prey_arg)


def make_factory(data: dict):
    """The run's EvaluatorFactory (task, prey, epochs, world options), checked by the task registry, the
    prey's loader and WorldConfig/TaskSpec; ConfigError under the config key that set a bad value."""
    from cone_mj.evaluate.factory import EvaluatorFactory
    from cone_mj.tasks.registry import TASKS

    t, p = data["task"], data["protocol"]
    check("task.name", checks.choice, t["name"], TASKS)
    family = TASKS[t["name"]]
    options, owners = task_options(data)
    selector = task_selector(t, family)
    prey = checked_prey(data["prey"])
    try:
        return EvaluatorFactory.make(
            t["name"],
            **selector,
            n_epochs=p["n_epochs"],
            prey=prey,
            arena_side=p["arena_side"],
            iterations=p["iterations"],
            idle_exclusion=idle_exclusion(data),
            approach_weight=p["approach_weight"],
            approach_rule=p["approach_rule"],
            **options,
        )
    except checks.CheckError as e:
        raise _task_error(e, family.selector, options, owners) from None
    except (ValueError, TypeError) as e:
        raise ConfigError(one_line(e)) from None
