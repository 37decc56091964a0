"""The config groups of conf/ and the registry each one mirrors: a conf/<group>/<option>.yaml per registered name
(tests/experiment/test_registries.py holds them together); the order is the one listings and errors use."""

from __future__ import annotations

GROUPS = ("method", "task", "protocol", "prey", "eval")  # the config groups of conf/ with a registry
PROTOCOLS = ("smoke", "quick", "lab", "search", "paper")  # the scales of SPEC §7 (and §11's search), smallest first
POOLS = ("local", "ray", "warp")  # where evaluations run: cone_mj.evaluate.pools.local / .ray / .warp


def group_options(group: str) -> tuple[str, ...]:
    """The registered options of a config group, in listing order (empty for a group without a registry)."""
    if group == "method":
        from cone_mj.evo.registry import method_names

        return method_names()
    if group == "task":
        from cone_mj.tasks.registry import TASK_NAMES

        return TASK_NAMES
    if group == "prey":
        from cone_mj.control.prey import PREY_POLICIES

        return tuple(PREY_POLICIES)
    return {"protocol": PROTOCOLS, "eval": POOLS}.get(group, ())


def ordered(group: str, options) -> list[str]:
    """Options as listed: the registered ones in registry order, then any others (e.g. from --config-dir) sorted."""
    known = group_options(group)
    options = list(options)
    return [o for o in known if o in options] + sorted(o for o in options if o not in known)
