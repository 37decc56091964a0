"""Protocol settings that differ between runs of one protocol name become keys of their own.

A run's command line (Hydra's overrides.yaml) names what it changed, but a committed run keeps only
config.yaml; without this, `protocol=lab protocol.generations=150` would read as plain `lab` and pool
with (or be dropped as a repeat of) the 50-generation runs.
"""

from __future__ import annotations

# protocol fields that are identity columns already (results.ID_COLUMNS)
COVERED = frozenset({"name", "physics", "idle_exclusion", "approach_weight", "approach_rule"})


def settings(config: dict) -> dict[str, object]:
    """The run's protocol scalars as `protocol.<key>` (nested mappings dotted), without the covered ones."""
    out: dict[str, object] = {}

    def walk(node: dict, prefix: str) -> None:
        for k, v in node.items():
            if isinstance(v, dict):
                walk(v, f"{prefix}{k}.")
            elif not isinstance(v, list) and (prefix or k not in COVERED):
                out[f"protocol.{prefix}{k}"] = v

    protocol = config.get("protocol")
    walk(protocol if isinstance(protocol, dict) else {}, "")
    return out


def varying(names: list[str], per_run: list[dict[str, object]]) -> list[str]:
    """The `protocol.<key>`s whose value differs between two runs of the same protocol name, in first-seen
    order."""
    seen: dict[tuple[str, str], str] = {}
    keys: list[str] = []
    for name, values in zip(names, per_run, strict=True):
        for k, v in values.items():
            text = repr(v)
            if seen.setdefault((name, k), text) != text and k not in keys:
                keys.append(k)
    # a key one run lacks (written before it existed) is not a difference by itself
    return keys


__all__ = ["COVERED", "settings", "varying"]
