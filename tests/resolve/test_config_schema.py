"""An earlier version's config is migrated with the schema's own defaults (read from the schema's dataclasses,
so the two cannot part), once per config; plain data is typed against the schema like a composed config."""

import dataclasses

import pytest
from omegaconf.errors import ConfigKeyError

from cone_mj.resolve import config_schema
from cone_mj.resolve.config_schema import ADDED, Config, ProtocolConfig, migrate, typed


def test_migrate_fills_an_earlier_configs_keys_with_the_schemas_defaults():
    from cone_mj.resolve.config_schema import to_plain

    protocol = ProtocolConfig(name="quick", generations=1, n_epochs=1, iterations=1, arena_side=1.0)
    today = to_plain(Config(protocol=protocol))
    old = {
        "seed": 3,
        "method": {"name": "cne"},
        "task": {"name": "pursuit", "team_type": 4},
        "protocol": {"name": "quick", "n_epochs": 2},
        "prey": {"name": "evolved"},
        "eval": {"backend": "local"},
    }
    new = migrate(old)
    for group, keys in ADDED.items():
        node, given = (new, old) if group is None else (new[group], old[group])
        assert {k: node[k] for k in keys if k not in given} == {
            k: (today if group is None else today[group])[k] for k in keys if k not in given
        }, group
    assert new["eval"] == {"pool": "local"} and new["task"]["team_type"] == 4 and new["seed"] == 3
    assert new["protocol"]["approach_rule"] == "kth" and new["protocol"]["physics"] == "wheels"
    assert new["idle_exclusion"] is None and new["method"]["params"] == {} and new["prey"]["file"] is None
    assert migrate(new) == new and old["protocol"] == {"name": "quick", "n_epochs": 2}  # the input stays


def test_every_added_key_is_a_key_of_the_schema():
    groups = {f.name: f.default_factory for f in dataclasses.fields(Config)}
    for group, keys in ADDED.items():
        names = {f.name for f in dataclasses.fields(Config if group is None else groups[group])}
        assert set(keys) <= names, group


def test_a_filled_dict_is_a_fresh_one():
    a, b = migrate({"method": {"name": "cne"}}), migrate({"method": {"name": "cne"}})
    a["method"]["params"]["x"] = 1
    assert b["method"]["params"] == {} and config_schema.default(config_schema.MethodConfig, "params") == {}


def test_typed_data_is_migrated_once_and_checked(monkeypatch):
    calls = []
    real = config_schema.migrate
    monkeypatch.setattr(config_schema, "migrate", lambda data: calls.append(1) or real(data))
    protocol = {"name": "quick", "generations": 1, "n_epochs": 1, "iterations": 1, "arena_side": 1.0}
    data = typed({"protocol": protocol, "eval": {"backend": "local"}})
    assert calls == [1] and data["eval"]["pool"] == "local" and data["eval"]["workers"] is None
    with pytest.raises(ConfigKeyError):
        typed({"protocol": protocol, "nonsense": 1})


def test_a_default_is_read_from_a_field_whose_missing_marker_is_a_copy():
    """A Field copied (deepcopy, pickle by value) carries a copy of dataclasses.MISSING, not the singleton:
    the default is still its default, never a call of the marker (a TypeError once in a full make test)."""
    import copy

    from cone_mj.resolve.config_schema import default

    @dataclasses.dataclass
    class Node:
        kept: int | None = None
        made: dict = dataclasses.field(default_factory=dict)

    Node.__dataclass_fields__["kept"].default_factory = copy.deepcopy(dataclasses.MISSING)
    assert default(Node, "kept") is None and default(Node, "made") == {}
