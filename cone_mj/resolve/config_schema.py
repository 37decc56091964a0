"""The schema of a run's config (conf/config.yaml, SPEC §7): its keys, their types and their defaults, once.

Hydra composes against these dataclasses (experiment/schema.py registers them), so OmegaConf refuses unknown
keys and values of the wrong type; `typed` checks plain data (a run's config.yaml) the same way. `migrate`
brings an earlier version's config to today's keys: the keys it lacks (`ADDED`) get the schema's default,
which is the value such a run ran with, so the read side rebuilds any earlier run with today's code.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from omegaconf import II, MISSING, DictConfig, OmegaConf


@dataclass
class MethodConfig:
    name: str = "cone"  # a name of the method registry (cone_mj.evo.registry: the built-ins and entry points)
    population_size: int | None = None  # genotypes per population; null: paper default x protocol scale
    params: dict[str, Any] = field(default_factory=dict)  # further method parameters (docs/algorithms.md)


def _task_config() -> type:
    """TaskConfig: the task's name, one key per selector of the task registry (pursuit's team_type 1-10, paper
    Table 1; validation's task_id 1-3; an entry point's own, e.g. predators), and its world/task options."""
    from cone_mj.tasks.registry import TASKS, selectors

    default = TASKS["pursuit"]
    keys = [
        (s, int | None, field(default=default.default if s == default.selector else None))
        for s in selectors()
    ]
    fields = [
        ("name", str, field(default=default.name)),
        *keys,
        ("options", dict[str, Any], field(default_factory=dict)),
    ]
    return dataclasses.make_dataclass("TaskConfig", fields)


TaskConfig = _task_config()


@dataclass
class ProtocolConfig:
    name: str = MISSING
    generations: int = MISSING
    n_epochs: int = MISSING  # epochs per evaluation (lifetime)
    iterations: int = MISSING  # iterations per epoch
    arena_side: float = MISSING  # m (the paper: 10)
    population_scale: float = 1.0  # x the paper's population size when method.population_size is null
    idle_exclusion: bool = False  # the protocol's choice when the top-level idle_exclusion is null
    approach_weight: float = (
        0.0  # beyond the paper: + this x predators' closeness to the prey (docs/protocols.md)
    )
    approach_rule: str = (
        "kth"  # kth: the k-th closest predator's closeness; closest_k: the mean of the k closest
    )
    physics: str = "wheels"  # wheels | planar (docs/world.md); task.options.physics wins
    # method parameters of this scale; method.params win
    method_params: dict[str, Any] = field(default_factory=dict)


@dataclass
class PreyConfig:
    name: str = "evolved"  # a name of the prey registry (cone_mj.control.prey): evolved | braitenberg
    file: str | None = None  # an .npz of prey weights (control/nets.py PREY_SHAPES) instead of the named prey


@dataclass
class EvalConfig:
    pool: str = "local"  # where evaluations run: local (process pool) | ray (Ray actors) | warp (MuJoCo Warp)
    workers: int | None = II("workers")  # evaluation processes / Ray actors; null: one per core
    chunks_per_worker: int = 2
    address: str | None = (
        None  # ray: cluster address (e.g. ray://head:10001 or auto); null: start a local Ray
    )
    device: str = "cpu"  # warp: the Warp device, cpu | cuda | cuda:N
    nworld: int | None = None  # warp: worlds per device batch; null: 256 on cpu, 8192 on cuda


@dataclass
class LoggerConfig:
    """Where a run's metrics are mirrored beside metrics.csv (conf/logger/*.yaml; several: logger=[a,b])."""

    tensorboard: bool = False  # <run>/tensorboard/ event files
    mlflow: bool = False  # a run in an MLflow store
    wandb: bool = False  # a Weights & Biases run
    tracking_uri: str | None = (
        None  # mlflow: null = sqlite store runs/mlflow/ beside the run; or http://host:5000
    )
    experiment: str | None = (
        None  # mlflow experiment / wandb project; null: the sweep's directory, else cone_mj
    )
    wandb_mode: str = "offline"  # offline | online | disabled


@dataclass
class Config:
    method: MethodConfig = field(default_factory=MethodConfig)
    task: TaskConfig = field(default_factory=TaskConfig)
    protocol: ProtocolConfig = field(default_factory=ProtocolConfig)
    prey: PreyConfig = field(default_factory=PreyConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    logger: LoggerConfig = field(default_factory=LoggerConfig)
    seed: int = 0
    workers: int | None = None
    idle_exclusion: bool | None = None  # null: the protocol's choice (quick: true), else true/false
    render: bool = (
        True  # at the end: curves.png, capture.mp4 and capture.png in the run directory (no result changes)
    )
    resume: str | None = None


@dataclass
class OutsideConfig:
    """The `outside` block of a run written by an algorithm from outside cone_mj (experiment/outside_run.py):
    absent from every built-in run's config.yaml and from the command line's schema (Config)."""

    kind: str = MISSING  # problem (teams through cone_mj.Problem) | policy (trained on the gym env)
    budget: int = MISSING  # in budget_unit: the reference method's team evaluations, or environment steps
    budget_unit: str = MISSING  # team evaluations | environment steps
    reference_method: str = MISSING  # the built-in method whose budget, evaluator and settings it ran with
    reference_params: dict[str, Any] = field(default_factory=dict)  # that method's method.params


OUTSIDE = "outside"  # the optional top-level key of OutsideConfig; absent (None): a built-in method's run


def outside(data: dict) -> dict | None:
    """A config's `outside` block checked against OutsideConfig (ConfigError, one line, otherwise), None when
    the run is a built-in method's."""
    from omegaconf.errors import OmegaConfBaseException

    from cone_mj.core.checks import one_line
    from cone_mj.resolve.config_error import ConfigError

    block = data.get(OUTSIDE)
    if block is None:
        return None
    try:
        merged = OmegaConf.merge(OmegaConf.structured(OutsideConfig), block)
        return OmegaConf.to_container(merged, resolve=True, throw_on_missing=True)
    except (OmegaConfBaseException, ValueError) as e:
        raise ConfigError(f"{OUTSIDE}: {one_line(e)}") from None


def reference_config(data: dict) -> dict:
    """The config a run's evaluator and settings are rebuilt from: an outside run's with its reference method
    in place of the algorithm (and no `outside` block); a built-in run's as it is."""
    block = outside(data)
    if block is None:
        return data
    method = {**data["method"], "name": block["reference_method"], "params": block["reference_params"]}
    return {**{k: v for k, v in data.items() if k != OUTSIDE}, "method": method}


# keys that an earlier version's config.yaml may lack (group -> keys; None: the top level). Each gets the
# schema's default, the value such a run ran with: a default changed later must be written here as the old
# value instead.
ADDED = {
    "method": ("population_size", "params"),
    "task": ("team_type", "task_id", "options"),
    "protocol": (
        "population_scale",
        "idle_exclusion",
        "approach_weight",
        "approach_rule",
        "physics",
        "method_params",
    ),
    "prey": ("name", "file"),
    None: ("seed", "idle_exclusion"),
}


def default(node: type, key: str):
    """The schema's default of `key` in the dataclass `node` (a fresh one where it is made by a factory)."""
    f = {f.name: f for f in dataclasses.fields(node)}[key]
    # callable, not `is dataclasses.MISSING`: a copied Field carries a copy of MISSING (seen in a make test)
    return f.default_factory() if callable(f.default_factory) else f.default


def migrate(data: dict) -> dict:
    """A config written by an earlier version, in today's keys (eval.backend is now eval.pool; the ADDED keys
    it lacks get the schema's default); a config of this version comes back equal, the input unchanged."""
    data = dict(data)
    ev = data.get("eval")
    if isinstance(ev, dict) and "backend" in ev and "pool" not in ev:
        data["eval"] = {("pool" if k == "backend" else k): v for k, v in ev.items()}
    groups = {f.name: f.default_factory for f in dataclasses.fields(Config)}
    for group, keys in ADDED.items():
        node = data if group is None else data.get(group)
        if isinstance(node, dict) and any(k not in node for k in keys):
            schema = Config if group is None else groups[group]
            filled = {k: default(schema, k) for k in keys if k not in node}
            data = {**data, **filled} if group is None else {**data, group: {**node, **filled}}
    return data


def to_plain(cfg) -> dict:
    """A DictConfig (or a Config dataclass) as a plain, resolved dict without Hydra's node."""
    if dataclasses.is_dataclass(cfg):
        cfg = OmegaConf.structured(cfg)
    # resolve everything but Hydra's node (its job fields exist only in a job)
    if isinstance(cfg, DictConfig):
        return {
            k: OmegaConf.to_container(v, resolve=True) if isinstance(v, DictConfig) else v
            for k in cfg.keys()
            if k != "hydra"
            for v in (cfg[k],)
        }
    return {k: v for k, v in dict(cfg).items() if k != "hydra"}


def typed(data: dict) -> dict:
    """Plain data (a composed config, a run's config.yaml) in today's keys, migrated once, checked against the
    schema and resolved, as a plain dict; OmegaConf's error on an unknown key or a value of the wrong type."""
    return OmegaConf.to_container(OmegaConf.merge(OmegaConf.structured(Config), migrate(data)), resolve=True)
