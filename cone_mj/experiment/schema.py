"""The structured configs of the `cone-mj` app: the schema of conf/config.yaml (SPEC §7).

Registered in Hydra's ConfigStore, they make OmegaConf refuse unknown keys and
values of the wrong type while Hydra composes; `cone_mj.experiment.plan`
checks the rest through the owners of each value.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from omegaconf import II, MISSING, DictConfig, OmegaConf

from cone_mj.rundir.config import migrate, task_tag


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
    keys = [(s, int | None, field(default=default.default if s == default.selector else None)) for s in selectors()]
    return dataclasses.make_dataclass("TaskConfig", [
        ("name", str, field(default=default.name)), *keys,
        ("options", dict[str, Any], field(default_factory=dict)),
    ])  # fmt: skip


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
    approach_weight: float = 0.0  # beyond the paper: + this x predators' closeness to the prey per iteration (docs/protocols.md)
    approach_rule: str = "kth"  # kth: the k-th closest predator's closeness; closest_k: the mean of the k closest
    physics: str = "wheels"  # wheels | planar (docs/world.md); task.options.physics wins
    method_params: dict[str, Any] = field(default_factory=dict)  # method parameters of this scale; method.params win


@dataclass
class PreyConfig:
    name: str = "evolved"  # a name of the prey registry (cone_mj.control.prey): evolved | braitenberg
    file: str | None = None  # an .npz of prey weights (control/nets.py PREY_SHAPES) instead of the named prey


@dataclass
class EvalConfig:
    pool: str = "local"  # where evaluations run: local (process pool) | ray (Ray actors) | warp (MuJoCo Warp)
    workers: int | None = II("workers")  # evaluation processes / Ray actors; null: one per core
    chunks_per_worker: int = 2
    address: str | None = None  # ray: cluster address (e.g. ray://head:10001 or auto); null: start a local Ray
    device: str = "cpu"  # warp: the Warp device, cpu | cuda | cuda:N
    nworld: int | None = None  # warp: worlds per device batch; null: 256 on cpu, 8192 on cuda


@dataclass
class LoggerConfig:
    """Where a run's metrics are mirrored beside metrics.csv (conf/logger/*.yaml; several: logger=[a,b])."""

    tensorboard: bool = False  # <run>/tensorboard/ event files
    mlflow: bool = False  # a run in an MLflow store
    wandb: bool = False  # a Weights & Biases run
    tracking_uri: str | None = None  # mlflow: null = sqlite store runs/mlflow/ beside the run; or http://host:5000 ...
    experiment: str | None = None  # mlflow experiment / wandb project; null: the sweep's directory, else cone_mj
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
    render: bool = True  # at the end: curves.png, capture.mp4 and capture.png in the run directory (no result changes)
    resume: str | None = None


def register() -> None:
    """Register the schema (`config_schema`, used by conf/config.yaml), a `method/<name>` and `task/<name>` default
    for each registered method and task family without a YAML (an entry point's), and the resolvers; idempotent."""
    from hydra.core.config_store import ConfigStore

    from cone_mj.experiment.groups import config_stored, options_text, selectors_text

    store = ConfigStore.instance()
    store.store(name="config_schema", node=Config)
    for name in config_stored("method"):
        store.store(group="method", name=name, node=MethodConfig(name=name))
    from cone_mj.tasks.registry import TASKS, selectors

    for name in config_stored("task"):  # an entry point's family: its own selector at its default, the others null
        family = TASKS[name]
        store.store(group="task", name=name,
                    node=TaskConfig(name=name, **{k: family.default if k == family.selector else None
                                                  for k in selectors()}))  # fmt: skip
    if not OmegaConf.has_resolver("cone_mj_task_tag"):
        OmegaConf.register_new_resolver("cone_mj_task_tag", task_tag)
    if not OmegaConf.has_resolver("cone_mj_options"):  # --help's lists of options (conf/config.yaml)
        OmegaConf.register_new_resolver("cone_mj_options", options_text)
    if not OmegaConf.has_resolver("cone_mj_selectors"):  # --help's task.<selector> lines
        OmegaConf.register_new_resolver("cone_mj_selectors", selectors_text)


def to_plain(cfg) -> dict:
    """A DictConfig (or a Config dataclass) as a plain, resolved dict without Hydra's node."""
    if dataclasses.is_dataclass(cfg):
        cfg = OmegaConf.structured(cfg)
    if isinstance(cfg, DictConfig):  # resolve everything but Hydra's node (its job fields exist only in a job)
        return {k: OmegaConf.to_container(v, resolve=True) if isinstance(v, DictConfig) else v
                for k in cfg.keys() if k != "hydra" for v in (cfg[k],)}
    return {k: v for k, v in dict(cfg).items() if k != "hydra"}


def structured(data) -> DictConfig:
    """Plain data (e.g. a run's config.yaml) checked against the schema: unknown keys or bad types raise."""
    return OmegaConf.merge(OmegaConf.structured(Config), migrate(dict(data)))


def allowed_keys(path: str) -> list[str] | None:
    """Keys the schema allows under dotted `path` ('' = top level), or None when the path is free-form."""
    node = Config
    for part in [p for p in path.split(".") if p]:
        fields = {f.name: f for f in dataclasses.fields(node)}
        if part not in fields:
            return []
        f = fields[part]
        if f.default_factory is dataclasses.MISSING or not dataclasses.is_dataclass(f.default_factory):
            return None
        node = f.default_factory
    return [f.name for f in dataclasses.fields(node)]


def field_type(path: str) -> str | None:
    """The schema's type of the key at dotted `path` as text (e.g. 'int | None'), or None if it has none."""
    parent, _, leaf = path.rpartition(".")
    node = Config
    for part in [p for p in parent.split(".") if p]:
        f = {f.name: f for f in dataclasses.fields(node)}.get(part)
        if f is None or f.default_factory is dataclasses.MISSING or not dataclasses.is_dataclass(f.default_factory):
            return None
        node = f.default_factory
    f = {f.name: f for f in dataclasses.fields(node)}.get(leaf)
    return None if f is None else str(f.type)
