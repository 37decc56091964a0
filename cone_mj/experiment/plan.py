"""From a composed config to a `Plan`: everything one run needs, resolved and checked (SPEC §7).

Every value is checked once, by its owner: the world and task options by
WorldConfig/TaskSpec (through the task registry), the method's by its Params,
the prey by its loader; this module checks only the runner's own keys and
maps an owner's `CheckError` to the config key the user typed.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from typing import Any

from cone_mj.core import checks
from cone_mj.core.layout import CONTROLLER_GENES, N_HIDDEN, NEURON_GENES
from cone_mj.experiment import memory
from cone_mj.experiment.groups import POOLS
from cone_mj.experiment.schema import structured, task_tag, to_plain
from cone_mj.tasks.spec import TaskSpec

# the parts of a config that change results (a resumed run must match them); eval, workers, render, resume do not
RESULT_KEYS = ("method", "task", "protocol", "prey", "seed", "idle_exclusion")
# task options that other config entries own, and the key that owns each
OWNED_TASK_OPTIONS = {"arena_side": "protocol.arena_side", "iterations": "protocol.iterations",
                      "idle_exclusion": "idle_exclusion", "approach_weight": "protocol.approach_weight",
                      "approach_rule": "protocol.approach_rule"}  # fmt: skip
SEED_MAX = 2**63 - 1  # seeds travel as int64 (checkpoints, best_team.npz)
# what ray.init(address=...) accepts: an existing cluster (auto, local), its GCS (host:port) or a Ray client
_RAY_ADDRESS = re.compile(r"auto|local|(ray://)?(\[[0-9A-Fa-f:]+\]|[A-Za-z0-9][A-Za-z0-9._-]*):[0-9]{1,5}")


class ConfigError(ValueError):
    """A config value that is not allowed; the message is one line naming the value and what is allowed."""


@dataclass(frozen=True)
class Plan:
    """A validated config, resolved into what a run needs."""

    config: dict  # the whole config as plain data (resolved)
    method: str  # registry name
    method_params: dict  # n_predators, population_size and method.params
    factory: Any  # EvaluatorFactory
    task: TaskSpec  # the resolved task, built once
    generations: int
    pool: str  # where evaluations run: local | ray | warp
    workers: int | None
    chunks_per_worker: int
    address: str | None
    seed: int
    render: bool = True  # curves.png, capture.mp4 and capture.png at the end of the run
    device: str = "cpu"  # eval=warp: the Warp device (checked: cpu, cuda:N)
    nworld: int | None = None  # eval=warp: worlds per device batch (null: the device's default)

    @property
    def fingerprint(self) -> dict:
        """The result-affecting part of the config: a resumed run must match it."""
        return {k: self.config[k] for k in RESULT_KEYS}

    @property
    def label(self) -> str:
        t = self.config["task"]
        return f"{self.config['method']['name']}_{task_tag(t['name'], t['team_type'], t['task_id'])}"

    def make_method(self):
        from cone_mj.evo import make_method

        return make_method(self.method, seed=self.seed, **self.method_params)


def one_line(error: BaseException) -> str:
    """The first meaningful line of an exception message (OmegaConf/Hydra messages span many lines)."""
    for line in str(error).strip().splitlines():
        if line.strip():
            return line.strip()
    return type(error).__name__


def _check(key: str, fn, *args, **kwargs):
    """Run one check of core.checks under the config key `key`; ConfigError (one line) when it fails."""
    try:
        return fn(key, *args, **kwargs)
    except checks.CheckError as e:
        raise ConfigError(str(e)) from None


def unknown_key(error) -> ConfigError:
    """An OmegaConf error for a key the schema does not have, as one line listing the keys it has."""
    import difflib

    from cone_mj.experiment.schema import allowed_keys

    key = str(getattr(error, "full_key", "") or "")
    parent, _, leaf = key.rpartition(".")
    allowed = allowed_keys(parent) or []
    close = difflib.get_close_matches(leaf, allowed, n=1)
    hint = f" (did you mean {(parent + '.') if parent else ''}{close[0]}?)" if close else ""
    where = f"of {parent} " if parent else ""
    return ConfigError(f"unknown key {key}{hint}: the keys {where}are {', '.join(allowed)}")


def _typed(data) -> dict:
    """Plain data checked against the schema (unknown keys, wrong types), as a plain dict."""
    from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException

    try:
        return to_plain(structured(data))
    except (ConfigAttributeError, ConfigKeyError) as e:
        raise unknown_key(e) from None
    except OmegaConfBaseException as e:
        raise ConfigError(f"{getattr(e, 'full_key', '') or 'config'}: {one_line(e)}") from None


def _task_error(e: checks.CheckError, selector: str, options: dict, owners: dict) -> ConfigError:
    """An owner's error on a task or world value, under the config key that set it."""
    keys = {selector: f"task.{selector}", "team_type": "task.team_type", "task_id": "task.task_id",
            **OWNED_TASK_OPTIONS, **{k: f"task.options.{k}" for k in options}, **owners}  # fmt: skip
    key = keys.get(e.name)
    return ConfigError(str(e.renamed(key)) if key else str(e))


def _warp_device(ev: dict, task: TaskSpec) -> str:
    """eval=warp's checks, before anything runs: MuJoCo Warp importable, the device there, nworld in its memory."""
    from cone_mj.evaluate import warp_device

    try:
        warp_device.import_warp()
        device = warp_device.resolve_device(ev["device"])
        nworld = warp_device.default_nworld(device) if ev["nworld"] is None else ev["nworld"]
        from cone_mj.world.builder import build

        model, _ = build(task.world)
        warp_device.check_nworld(model, nworld, task.world.n_robots, device)
    except checks.CheckError as e:
        raise ConfigError(str(e)) from None
    return device


def plan(cfg) -> Plan:
    """Validate a composed config (DictConfig, dataclass or dict) and resolve it; ConfigError on a bad value."""
    data = _typed(cfg if isinstance(cfg, dict) else to_plain(cfg))
    m, t, p, prey, ev = data["method"], data["task"], data["protocol"], data["prey"], data["eval"]

    # the runner's own keys
    for key in ("generations", "n_epochs"):
        _check(f"protocol.{key}", checks.integer, p[key], 1)
    _check("protocol.population_scale", checks.real, p["population_scale"], 0.0, 1.0, open_low=True)
    _check("seed", checks.integer, data["seed"], 0, SEED_MAX)
    _check("workers", checks.integer, data["workers"], 0, null="one per core")
    _check("protocol.idle_exclusion", checks.boolean, p["idle_exclusion"])
    _check("idle_exclusion", checks.boolean, data["idle_exclusion"], null="the protocol's")
    _check("render", checks.boolean, data["render"])
    idle = p["idle_exclusion"] if data["idle_exclusion"] is None else data["idle_exclusion"]
    resume = data["resume"]
    if resume is not None and not str(resume).strip():
        raise ConfigError("resume='' is not allowed: give the run directory to continue, resume=runs/<dir>")

    # where evaluations run
    _check("eval.pool", checks.choice, ev["pool"], POOLS)
    if ev["pool"] == "warp":
        _check("eval.workers", checks.integer, ev["workers"], 0, 0, null="this process drives the device")
    else:
        _check("eval.workers", checks.integer, ev["workers"], 0 if ev["pool"] == "local" else 1, null="one per core")
    _check("eval.nworld", checks.integer, ev["nworld"], 1, null="the device's default")
    for key, unset in (("device", "cpu"), ("nworld", None)):
        if ev[key] != unset and ev["pool"] != "warp":
            raise ConfigError(f"eval.{key}={ev[key]!r} is not allowed with eval={ev['pool']}: it is for eval=warp")
    _check("eval.chunks_per_worker", checks.integer, ev["chunks_per_worker"], 1)
    if ev["pool"] == "local" and ev["workers"] is not None:  # the pool's own cap, before any process starts
        from cone_mj.evaluate.pools.local import check_worker_count

        try:
            check_worker_count(ev["workers"])
        except ValueError as e:
            raise ConfigError(str(e)) from None
    if ev["address"] is not None and ev["pool"] != "ray":
        raise ConfigError(f"eval.address={ev['address']!r} is not allowed with eval={ev['pool']}: it is for eval=ray")
    if ev["address"] is not None and not _RAY_ADDRESS.fullmatch(str(ev["address"])):
        raise ConfigError(f"eval.address={ev['address']!r} is not allowed: it must be auto, local, HOST:PORT or "
                          "ray://HOST:PORT (or null: start a local Ray)")

    # the task (the registry and WorldConfig/TaskSpec check every task and world value)
    from cone_mj.tasks.registry import TASKS

    _check("task.name", checks.choice, t["name"], TASKS)
    family = TASKS[t["name"]]
    options = dict(t["options"])
    owners = {"physics": "task.options.physics" if "physics" in options else "protocol.physics"}
    options.setdefault("physics", p["physics"])  # the protocol's physics unless task.options sets it
    for key, owner in OWNED_TASK_OPTIONS.items():
        if key in options:
            raise ConfigError(f"task.options.{key} is not allowed: set {owner}= instead")
    other = "task_id" if family.selector == "team_type" else "team_type"
    if t[other] is not None:
        raise ConfigError(f"task.{other}={t[other]!r} is not allowed for task={t['name']}: use task.{family.selector}")

    # the prey (its loader checks names and files)
    from cone_mj.control.prey import PREY_POLICIES, make_prey

    _check("prey.name", checks.choice, prey["name"], PREY_POLICIES)
    prey_arg = prey["file"] if prey["file"] is not None else prey["name"]
    if prey["file"] is not None and not str(prey["file"]).endswith(".npz"):
        raise ConfigError(f"prey.file={prey['file']!r} is not allowed: it must be an .npz of prey weights")
    try:
        make_prey(prey_arg)
    except (ValueError, OSError, KeyError) as e:
        raise ConfigError(f"prey: {one_line(e)}") from None

    from cone_mj.evaluate.factory import EvaluatorFactory

    try:
        factory = EvaluatorFactory.make(
            t["name"], **{family.selector: t[family.selector]}, n_epochs=p["n_epochs"], prey=str(prey_arg),
            arena_side=p["arena_side"], iterations=p["iterations"], idle_exclusion=idle,
            approach_weight=p["approach_weight"], approach_rule=p["approach_rule"], **options,
        )  # fmt: skip
    except checks.CheckError as e:
        raise _task_error(e, family.selector, options, owners) from None
    except (ValueError, TypeError) as e:
        raise ConfigError(one_line(e)) from None
    task = factory.spec()
    device = _warp_device(ev, task) if ev["pool"] == "warp" else "cpu"

    # the method (its Params check every parameter)
    from cone_mj.evo.registry import get as get_method
    from cone_mj.evo.registry import method_names

    _check("method.name", checks.choice, m["name"], method_names())
    entry = get_method(m["name"])
    _check("method.population_size", checks.integer, m["population_size"], 1,
           null="the paper default x protocol.population_scale")
    params = {**dict(p["method_params"]), **dict(m["params"])}
    fields = sorted(f.name for f in dataclasses.fields(entry.Params))
    for key in params:
        where = "method.params" if key in m["params"] else "protocol.method_params"
        if key in ("n_predators", "population_size"):
            owner = "task" if key == "n_predators" else "method.population_size"
            raise ConfigError(f"{where}.{key} is not allowed: it is set by {owner}")
        if key not in fields:
            allowed = ", ".join(f for f in fields if f not in ("n_predators", "population_size"))
            raise ConfigError(f"{where}.{key} is not a parameter of {m['name']}: allowed are {allowed}")

    def method_error(e: Exception) -> ConfigError:
        if isinstance(e, checks.CheckError) and e.reason == "too large for this machine":
            return ConfigError(str(e))
        if isinstance(e, checks.CheckError) and e.name in params:
            where = "method.params" if e.name in m["params"] else "protocol.method_params"
            return ConfigError(f"method {m['name']}: {e.renamed(f'{where}.{e.name}')}")
        return ConfigError(f"method {m['name']}: {one_line(e)}")

    size = m["population_size"]
    try:
        if size is None:  # the method's share of the equal budget, at the protocol's scale
            probe = entry.Params(n_predators=task.n_predators, **{**params, **entry.fixed})
            size = probe.population_for(p["population_scale"])
        method_params = {"n_predators": task.n_predators, "population_size": size, **params}
        sized = entry.Params(**{**method_params, **entry.fixed})  # no arrays yet: the sizes, checked for memory
        memory.check_fits(sized, p["n_epochs"], "method.population_size" if m["population_size"] is not None
                          else "protocol.population_scale")  # fmt: skip
        result = Plan(config=data, method=m["name"], method_params=method_params, factory=factory, task=task,
                      generations=p["generations"], pool=ev["pool"], workers=ev["workers"],
                      chunks_per_worker=ev["chunks_per_worker"], address=ev["address"], seed=data["seed"],
                      render=bool(data["render"]), device=device, nworld=ev["nworld"])  # fmt: skip
        genes = result.make_method().params.controller_genes  # the method's own checks (elite, ranges, variants)
    except (ValueError, TypeError) as e:
        raise method_error(e) from None
    if genes != CONTROLLER_GENES:
        where = lambda k: "method.params" if k in m["params"] else "protocol.method_params"  # noqa: E731
        layout = ", ".join(f"{where(k)}.{k}={params[k]}" for k in ("hidden_units", "neuron_genes") if k in params)
        raise ConfigError(f"method {m['name']}: {layout} is not allowed: "
                          f"the predator network is {CONTROLLER_GENES} genes "
                          f"({N_HIDDEN} hidden units x {NEURON_GENES}, docs/interfaces.md)")
    return result
