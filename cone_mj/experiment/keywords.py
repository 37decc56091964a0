"""Keyword arguments as command-line overrides: how `cone_mj.Problem(**overrides)` reaches the config that
`cone-mj key=value ...` composes."""

from __future__ import annotations

from cone_mj.tasks.registry import selectors


def override(key: str, value) -> str:
    """One keyword as a command-line override: `a__b` is `a.b`, a task family's selector is `task.<it>`, and
    the value is written as Hydra reads it (None null, booleans true/false, lists [a,b])."""
    key = key.replace("__", ".")
    if key in selectors():
        key = f"task.{key}"
    return f"{key}={_hydra_value(value)}"


def _hydra_value(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_hydra_value(v) for v in value) + "]"
    return str(value)
