"""Structured configs of the `cone-mj` app and their validation (SPEC §7).

The dataclasses below are registered in Hydra's ConfigStore as the schema of
`conf/config.yaml`: OmegaConf refuses unknown keys and values of the wrong
type; `plan()` checks everything else (ranges, choices, the task, the prey and
the method's parameters) and raises `ConfigError` with one line naming the
value and what is allowed. A valid config becomes a `Plan`: everything a run
needs, resolved (population sizes, the evaluator factory, the backend).
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass, field
from typing import Any

from omegaconf import II, MISSING, DictConfig, OmegaConf

# config group -> option -> what it selects (the YAML files in conf/ mirror this)
METHOD_OPTIONS = {
    "cne": "cne", "ccga": "ccga", "mesp": "mesp", "cone": "cone",
    "cone1": "cone-1", "cone2": "cone-2", "cone3": "cone-3", "cone4": "cone-4",
}  # fmt: skip
TASK_OPTIONS = ("pursuit", "validation")
PROTOCOL_OPTIONS = ("smoke", "quick", "lab", "paper")
PREY_OPTIONS = ("evolved", "braitenberg")
EVAL_OPTIONS = ("local", "ray")
GROUPS = {
    "method": tuple(METHOD_OPTIONS), "task": TASK_OPTIONS, "protocol": PROTOCOL_OPTIONS,
    "prey": PREY_OPTIONS, "eval": EVAL_OPTIONS,
}  # fmt: skip
# the parts of a config that change results (a resumed run must match them); eval, workers, resume do not
RESULT_KEYS = ("method", "task", "protocol", "prey", "seed", "idle_exclusion")
# task options that other config entries own
_OWNED_TASK_OPTIONS = {"arena_side": "protocol.arena_side", "iterations": "protocol.iterations",
                       "idle_exclusion": "idle_exclusion", "approach_weight": "protocol.approach_weight"}  # fmt: skip

# what ray.init(address=...) accepts: an existing cluster (auto, local), its GCS (host:port) or a Ray client
_RAY_ADDRESS = re.compile(r"auto|local|(ray://)?(\[[0-9A-Fa-f:]+\]|[A-Za-z0-9][A-Za-z0-9._-]*):[0-9]{1,5}")


class ConfigError(ValueError):
    """A config value that is not allowed; the message is one line naming the value and what is allowed."""


@dataclass
class MethodConfig:
    name: str = "cone"  # cne | ccga | mesp | cone | cone-1..cone-4
    population_size: int | None = None  # genotypes per population; null: paper default x protocol scale
    params: dict[str, Any] = field(default_factory=dict)  # further method parameters (docs/algorithms.md)


@dataclass
class TaskConfig:
    name: str = "pursuit"  # pursuit | validation
    team_type: int | None = 2  # pursuit: team type 1-10 (paper Table 1)
    task_id: int | None = None  # validation: task 1-3
    options: dict[str, Any] = field(default_factory=dict)  # world/task options (predator_speed, ...)


@dataclass
class ProtocolConfig:
    name: str = MISSING
    generations: int = MISSING
    n_epochs: int = MISSING  # epochs per evaluation (lifetime)
    iterations: int = MISSING  # iterations per epoch
    arena_side: float = MISSING  # m (the paper: 10)
    population_scale: float = 1.0  # x the paper's population size when method.population_size is null
    idle_exclusion: bool = False  # the protocol's choice when the top-level idle_exclusion is null
    approach_weight: float = 0.0  # beyond the paper: + this x predators' closeness to the prey per iteration (docs/protocols.md)
    physics: str = "wheels"  # wheels | planar (docs/world.md); task.options.physics wins
    method_params: dict[str, Any] = field(default_factory=dict)  # method parameters of this scale; method.params win


@dataclass
class PreyConfig:
    name: str = "evolved"  # evolved (assets/prey, the paper's choice) | braitenberg
    file: str | None = None  # an .npz of prey weights (w_hidden (5, 8), w_out (2, 5)) instead of the named prey


@dataclass
class EvalConfig:
    backend: str = "local"  # local (process pool) | ray
    workers: int | None = II("workers")  # evaluation processes / Ray actors; null: one per core
    chunks_per_worker: int = 2
    address: str | None = None  # ray: cluster address (e.g. ray://head:10001 or auto); null: start a local Ray


@dataclass
class Config:
    method: MethodConfig = field(default_factory=MethodConfig)
    task: TaskConfig = field(default_factory=TaskConfig)
    protocol: ProtocolConfig = field(default_factory=ProtocolConfig)
    prey: PreyConfig = field(default_factory=PreyConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    seed: int = 0
    workers: int | None = None
    idle_exclusion: bool | None = None  # null: the protocol's choice (quick: true), else true/false
    resume: str | None = None


def register() -> None:
    """Register the schema (`config_schema`, used by conf/config.yaml) and the resolvers; idempotent."""
    from hydra.core.config_store import ConfigStore

    ConfigStore.instance().store(name="config_schema", node=Config)
    if not OmegaConf.has_resolver("cone_mj_task_tag"):
        OmegaConf.register_new_resolver("cone_mj_task_tag", task_tag)


def task_tag(name, team_type=None, task_id=None) -> str:
    """Short task name for run directories: team2, val1."""
    if name == "pursuit" and team_type is not None:
        return f"team{team_type}"
    if name == "validation" and task_id is not None:
        return f"val{task_id}"
    return str(name)


@dataclass(frozen=True)
class Plan:
    """A validated config, resolved into what a run needs."""

    config: dict  # the whole config as plain data (resolved)
    method: str  # make_method name
    method_params: dict  # n_predators, population_size and method.params
    factory: Any  # EvaluatorFactory
    generations: int
    backend: str
    workers: int | None
    chunks_per_worker: int
    address: str | None
    seed: int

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


def _int(key: str, value, minimum: int, *, null: str | None = None) -> None:
    if value is None and null is not None:
        return
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        also = f" or null ({null})" if null else ""
        raise ConfigError(f"{key}={value!r} is not allowed: it must be an integer >= {minimum}{also}")


def _choice(key: str, value, allowed) -> None:
    if value not in allowed:
        raise ConfigError(f"{key}={value!r} is not allowed: choose one of {', '.join(map(str, allowed))}")


def to_plain(cfg) -> dict:
    """A DictConfig (or a Config dataclass) as a plain, resolved dict without Hydra's node."""
    if dataclasses.is_dataclass(cfg):
        cfg = OmegaConf.structured(cfg)
    if isinstance(cfg, DictConfig):
        cfg = OmegaConf.to_container(cfg, resolve=True)
    return {k: v for k, v in dict(cfg).items() if k != "hydra"}


def structured(data) -> DictConfig:
    """Plain data (e.g. a run's config.yaml) checked against the schema: unknown keys or bad types raise."""
    base = OmegaConf.structured(Config)
    return OmegaConf.merge(base, data)


def population_size(method: str, n_predators: int, scale: float, elite_fraction: float = 0.25) -> int:
    """The paper's population size x scale, rounded to whole sub-populations, never smaller than the elite needs."""
    from cone_mj.evo.genome import N_HIDDEN, default_population_size

    default = default_population_size(method, n_predators)
    subpops = N_HIDDEN if method in ("mesp", "cone") or method.startswith("cone-") else 1
    minimum = subpops * math.ceil(1.0 / elite_fraction - 1e-9)
    if scale == 1.0:
        return default
    return max(int(round(default * scale / subpops)) * subpops, minimum)


def plan(cfg) -> Plan:
    """Validate a composed config (DictConfig, dataclass or dict) and resolve it; ConfigError on a bad value."""
    try:
        data = to_plain(structured(to_plain(cfg) if not isinstance(cfg, dict) else cfg))
    except ConfigError:
        raise
    except Exception as e:  # omegaconf validation errors are multi-line
        raise ConfigError(one_line(e)) from None
    m, t, p, prey, ev = data["method"], data["task"], data["protocol"], data["prey"], data["eval"]

    # protocol
    for key in ("generations", "n_epochs", "iterations"):
        _int(f"protocol.{key}", p[key], 1)
    side = p["arena_side"]
    if not (isinstance(side, (int, float)) and math.isfinite(side) and side > 0):
        raise ConfigError(f"protocol.arena_side={side!r} is not allowed: it must be a positive number (m)")
    scale = p["population_scale"]
    if not (isinstance(scale, (int, float)) and math.isfinite(scale) and 0 < scale <= 1):
        raise ConfigError(f"protocol.population_scale={scale!r} is not allowed: it must lie in (0, 1]")
    approach = p["approach_weight"]
    if isinstance(approach, bool) or not (isinstance(approach, (int, float)) and 0 <= approach <= 1):
        raise ConfigError(f"protocol.approach_weight={approach!r} is not allowed: it must be a number in [0, 1] "
                          "(0: the paper's fitness alone)")

    # top level
    _int("seed", data["seed"], 0)
    _int("workers", data["workers"], 0, null="one per core")
    if data["idle_exclusion"] is not None and not isinstance(data["idle_exclusion"], bool):
        raise ConfigError(
            f"idle_exclusion={data['idle_exclusion']!r} is not allowed: it must be true, false or null (the protocol's)"
        )
    if not isinstance(p["idle_exclusion"], bool):
        raise ConfigError(f"protocol.idle_exclusion={p['idle_exclusion']!r} is not allowed: it must be true or false")
    idle = p["idle_exclusion"] if data["idle_exclusion"] is None else data["idle_exclusion"]

    # eval
    _choice("eval.backend", ev["backend"], EVAL_OPTIONS)
    _int("eval.workers", ev["workers"], 0 if ev["backend"] == "local" else 1, null="one per core")
    _int("eval.chunks_per_worker", ev["chunks_per_worker"], 1)
    if ev["address"] is not None and ev["backend"] != "ray":
        raise ConfigError(f"eval.address={ev['address']!r} is not allowed with eval=local: it is for eval=ray")
    if ev["address"] is not None and not _RAY_ADDRESS.fullmatch(str(ev["address"])):
        raise ConfigError(
            f"eval.address={ev['address']!r} is not allowed: it must be auto, local, HOST:PORT or ray://HOST:PORT "
            "(or null: start a local Ray)"
        )

    # task
    _choice("task.name", t["name"], TASK_OPTIONS)
    selector, other = ("team_type", "task_id") if t["name"] == "pursuit" else ("task_id", "team_type")
    if t[other] is not None:
        raise ConfigError(f"task.{other}={t[other]!r} is not allowed for task={t['name']}: use task.{selector}")
    value = t[selector]
    allowed = "1-10" if selector == "team_type" else "1-3"
    top = 10 if selector == "team_type" else 3
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= top:
        raise ConfigError(f"task.{selector}={value!r} is not allowed: it must be an integer in {allowed}")
    options = dict(t["options"])
    physics = options.pop("physics", p["physics"])  # the protocol's physics unless task.options sets it
    for key, owner in _OWNED_TASK_OPTIONS.items():
        if key in options:
            raise ConfigError(f"task.options.{key} is not allowed: set {owner}= instead")

    # prey
    _choice("prey.name", prey["name"], PREY_OPTIONS)
    prey_arg = prey["file"] if prey["file"] is not None else prey["name"]
    if prey["file"] is not None and not str(prey["file"]).endswith(".npz"):
        raise ConfigError(f"prey.file={prey['file']!r} is not allowed: it must be an .npz of prey weights")
    try:
        from cone_mj.control.prey import make_prey

        make_prey(prey_arg)
    except (ValueError, OSError, KeyError) as e:
        raise ConfigError(f"prey: {one_line(e)}") from None

    # the task and its evaluator factory (validates every world/task option)
    from cone_mj.evaluate.factory import EvaluatorFactory

    try:
        factory = EvaluatorFactory.make(
            t["name"], **{selector: value}, n_epochs=p["n_epochs"], prey=str(prey_arg),
            arena_side=float(side), iterations=p["iterations"], idle_exclusion=idle,
            approach_weight=float(approach), physics=physics, **options,
        )  # fmt: skip
        n_predators = factory.spec().n_predators
    except (ValueError, TypeError) as e:
        message = one_line(e)
        protocol_keys = ("arena_side", "iterations", "approach_weight") + (() if "physics" in t["options"] else ("physics",))
        for key in protocol_keys:  # name them as the protocol's keys
            if message.startswith(f"{key}="):
                message = f"protocol.{message}"
        raise ConfigError(message) from None

    # method
    _choice("method.name", m["name"], tuple(METHOD_OPTIONS.values()))
    _int("method.population_size", m["population_size"], 1, null="the paper default x protocol.population_scale")
    params = {**dict(p["method_params"]), **dict(m["params"])}
    name = m["name"]
    from cone_mj.evo import ALGORITHMS, VARIANTS

    params_cls = ALGORITHMS["cone" if name in VARIANTS else name].Params
    fields = sorted(f.name for f in dataclasses.fields(params_cls))
    for key in params:
        where = "method.params" if key in m["params"] else "protocol.method_params"
        if key in ("n_predators", "population_size"):
            owner = "task" if key == "n_predators" else "method.population_size"
            raise ConfigError(f"{where}.{key} is not allowed: it is set by {owner}")
        if key not in fields:
            allowed_params = ", ".join(f for f in fields if f not in ("n_predators", "population_size"))
            raise ConfigError(f"{where}.{key} is not a parameter of {name}: allowed are {allowed_params}")
    size = m["population_size"]
    if size is None:
        size = population_size(name, n_predators, float(scale), float(params.get("elite_fraction", 0.25)))
    method_params = {"n_predators": n_predators, "population_size": size, **params}
    result = Plan(
        config=data, method=name, method_params=method_params, factory=factory,
        generations=p["generations"], backend=ev["backend"], workers=ev["workers"],
        chunks_per_worker=ev["chunks_per_worker"], address=ev["address"], seed=data["seed"],
    )  # fmt: skip
    try:
        result.make_method()  # the method's own checks (elite size, ranges, variant flags)
    except (ValueError, TypeError) as e:
        raise ConfigError(f"method {name}: {one_line(e)}") from None
    return result


def one_line(error: BaseException) -> str:
    """The first meaningful line of an exception message (OmegaConf/Hydra messages span many lines)."""
    text = str(error).strip()
    for line in text.splitlines():
        line = line.strip()
        if line:
            return line
    return type(error).__name__
