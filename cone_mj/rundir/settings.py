"""What a run's config means for its evaluations: the task and its evaluator factory, the prey and the method
with its parameters (`Setup`), each value checked by its owner.

The runner's `Plan` is a Setup plus where and how long the run goes; the read side rebuilds a run's Setup from
its config.yaml (`setup`) to replay its best team or score the baselines on its held-out lifetimes, with the
same code, so both build the same evaluator.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from cone_mj.core import checks
from cone_mj.core.checks import one_line
from cone_mj.core.layout import CONTROLLER_GENES, N_HIDDEN, NEURON_GENES
from cone_mj.rundir import memory
from cone_mj.rundir.config import migrate
from cone_mj.tasks.spec import TaskSpec

# task options that other config entries own, and the key that owns each
OWNED_TASK_OPTIONS = {"arena_side": "protocol.arena_side", "iterations": "protocol.iterations",
                      "idle_exclusion": "idle_exclusion", "approach_weight": "protocol.approach_weight",
                      "approach_rule": "protocol.approach_rule"}  # fmt: skip


class ConfigError(ValueError):
    """A config value that is not allowed; the message is one line naming the value and what is allowed."""


@dataclass(frozen=True)
class Setup:
    """A run's evaluations as its config sets them: the method and its parameters, the evaluator factory, the task."""

    config: dict  # the whole config as plain data
    method: str  # registry name
    method_params: dict  # n_predators, population_size and method.params
    factory: Any  # EvaluatorFactory
    task: TaskSpec  # the resolved task, built once
    seed: int

    def make_method(self):
        from cone_mj.evo.registry import make_method

        return make_method(self.method, seed=self.seed, **self.method_params)


def check(key: str, fn, *args, **kwargs):
    """Run one check of core.checks under the config key `key`; ConfigError (one line) when it fails."""
    try:
        return fn(key, *args, **kwargs)
    except checks.CheckError as e:
        raise ConfigError(str(e)) from None


def _task_error(e: checks.CheckError, selector: str, options: dict, owners: dict) -> ConfigError:
    """An owner's error on a task or world value, under the config key that set it."""
    from cone_mj.tasks.registry import selectors

    keys = {**{s: f"task.{s}" for s in (selector, *selectors())}, **OWNED_TASK_OPTIONS,
            **{k: f"task.options.{k}" for k in options}, **owners}  # fmt: skip
    key = keys.get(e.name)
    return ConfigError(str(e.renamed(key)) if key else str(e))


def idle_exclusion(data: dict) -> bool:
    """The run's idle exclusion: the top-level key, else the protocol's."""
    return data["protocol"]["idle_exclusion"] if data["idle_exclusion"] is None else data["idle_exclusion"]


def physics(config: dict) -> tuple[str, str]:
    """The run's physics and the key that sets it: task.options.physics wins over protocol.physics (wheels in a
    config written before protocol.physics existed); the planner and the read side both read it here."""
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
    """The argument selecting the family's task: task.<its selector> (team_type, task_id, an entry point's own; its
    default in a config without the key); every other family's selector must be null."""
    from cone_mj.tasks.registry import selectors

    for other in selectors():
        if other != family.selector and t.get(other) is not None:
            raise ConfigError(f"task.{other}={t[other]!r} is not allowed for task={t['name']}: "
                              f"use task.{family.selector}")
    return {family.selector: t[family.selector]} if family.selector in t else {}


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
    """The run's EvaluatorFactory (task, prey, epochs, world options), checked by the task registry, the prey's
    loader and WorldConfig/TaskSpec; ConfigError under the config key that set a bad value."""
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
            t["name"], **selector, n_epochs=p["n_epochs"], prey=prey, arena_side=p["arena_side"],
            iterations=p["iterations"], idle_exclusion=idle_exclusion(data), approach_weight=p["approach_weight"],
            approach_rule=p["approach_rule"], **options,
        )  # fmt: skip
    except checks.CheckError as e:
        raise _task_error(e, family.selector, options, owners) from None
    except (ValueError, TypeError) as e:
        raise ConfigError(one_line(e)) from None


def given_params(data: dict) -> tuple[dict, dict]:
    """The method's parameters (protocol.method_params, then method.params, which win) and the key that set each."""
    m, p = data["method"], data["protocol"]
    params = {**dict(p["method_params"]), **dict(m["params"])}
    keys = {k: f"{'method.params' if k in m['params'] else 'protocol.method_params'}.{k}" for k in params}
    return params, keys


def checked_method(data: dict, task: TaskSpec) -> dict:
    """The method's parameters for this task (n_predators, population_size, the given ones), checked by its Params,
    the memory it needs and the Method built once; ConfigError under the key that set a bad value."""
    from cone_mj.evo.registry import get as get_method
    from cone_mj.evo.registry import make_method, method_names

    m, p = data["method"], data["protocol"]
    check("method.name", checks.choice, m["name"], method_names())
    entry = get_method(m["name"])
    check("method.population_size", checks.integer, m["population_size"], 1,
          null="the paper default x protocol.population_scale")
    params, keys = given_params(data)
    names = sorted(f.name for f in dataclasses.fields(entry.Params))
    for key in params:
        if key in ("n_predators", "population_size"):
            owner = "task" if key == "n_predators" else "method.population_size"
            raise ConfigError(f"{keys[key]} is not allowed: it is set by {owner}")
        if key in entry.Params.refused:
            raise ConfigError(f"{keys[key]} is not allowed for {m['name']}: {entry.Params.refused[key]}")
        if key not in names:
            allowed = ", ".join(f for f in names if f not in ("n_predators", "population_size"))
            raise ConfigError(f"{keys[key]} is not a parameter of {m['name']}: allowed are {allowed}")
    size = m["population_size"]
    try:
        if size is None:  # the method's share of the equal budget, at the protocol's scale
            probe = entry.Params(n_predators=task.n_predators, **{**params, **entry.fixed})
            size = probe.population_for(p["population_scale"])
        method_params = {"n_predators": task.n_predators, "population_size": size, **params}
        sized = entry.Params(**{**method_params, **entry.fixed})  # no arrays yet: the sizes, checked for memory
        memory.check_fits(sized, p["n_epochs"], "method.population_size" if m["population_size"] is not None
                          else "protocol.population_scale")  # fmt: skip
        genes = make_method(m["name"], seed=data["seed"], **method_params).params.controller_genes  # its own checks
    except (ValueError, TypeError) as e:
        if isinstance(e, checks.CheckError) and e.reason == "too large for this machine":
            raise ConfigError(str(e)) from None
        if isinstance(e, checks.CheckError) and e.name in params:
            raise ConfigError(f"method {m['name']}: {e.renamed(keys[e.name])}") from None
        raise ConfigError(f"method {m['name']}: {one_line(e)}") from None
    if genes != CONTROLLER_GENES:
        layout = ", ".join(f"{keys[k]}={params[k]}" for k in ("hidden_units", "neuron_genes") if k in params)
        raise ConfigError(f"method {m['name']}: {layout} is not allowed: "
                          f"the predator network is {CONTROLLER_GENES} genes "
                          f"({N_HIDDEN} hidden units x {NEURON_GENES}, docs/interfaces.md)")
    return method_params


def setup(data: dict, factory=None, **fields):
    """The Setup of a config (an earlier version's keys migrated): its task and prey (`make_factory`) and its
    method (`checked_method`); ConfigError (one line) on a bad value. `fields` (with `factory`, already made)
    build a subclass instead (`cls=`: the runner's Plan)."""
    cls = fields.pop("cls", Setup)
    data = migrate(data)
    factory = make_factory(data) if factory is None else factory
    task = factory.spec()
    return cls(config=data, method=data["method"]["name"], method_params=checked_method(data, task),
               factory=factory, task=task, seed=data["seed"], **fields)  # fmt: skip
