"""The config schema's face to Hydra and the command line: `register` stores the schema (the dataclasses of
cone_mj.resolve.config_schema, used by conf/config.yaml) in Hydra's ConfigStore, so OmegaConf refuses unknown
keys and values of the wrong type while Hydra composes; `allowed_keys` and `field_type` name the keys and
types a refusal lists.
"""

from __future__ import annotations

import dataclasses

from omegaconf import OmegaConf

from cone_mj.resolve.config_schema import Config, MethodConfig, TaskConfig
from cone_mj.resolve.task import task_tag


def register() -> None:
    """Register the schema (`config_schema`, used by conf/config.yaml), a `method/<name>` and `task/<name>`
    default for each method and task family without a YAML (an entry point's), the resolvers; idempotent."""
    from hydra.core.config_store import ConfigStore

    from cone_mj.experiment.groups import config_stored, options_text, selectors_text

    store = ConfigStore.instance()
    store.store(name="config_schema", node=Config)
    for name in config_stored("method"):
        store.store(group="method", name=name, node=MethodConfig(name=name))
    from cone_mj.tasks.registry import TASKS, selectors

    # an entry point's family: its own selector at its default, the others null
    for name in config_stored("task"):
        family = TASKS[name]
        keys = {k: family.default if k == family.selector else None for k in selectors()}
        store.store(group="task", name=name, node=TaskConfig(name=name, **keys))
    if not OmegaConf.has_resolver("cone_mj_task_tag"):
        OmegaConf.register_new_resolver("cone_mj_task_tag", task_tag)
    if not OmegaConf.has_resolver("cone_mj_options"):  # --help's lists of options (conf/config.yaml)
        OmegaConf.register_new_resolver("cone_mj_options", options_text)
    if not OmegaConf.has_resolver("cone_mj_selectors"):  # --help's task.<selector> lines
        OmegaConf.register_new_resolver("cone_mj_selectors", selectors_text)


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
        if (
            f is None
            or f.default_factory is dataclasses.MISSING
            or not dataclasses.is_dataclass(f.default_factory)
        ):
            return None
        node = f.default_factory
    f = {f.name: f for f in dataclasses.fields(node)}.get(leaf)
    return None if f is None else str(f.type)
