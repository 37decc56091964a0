"""What loggers receive: metrics.csv cells as scalars, the resolved config as flat parameters, the test as
scalars."""

from __future__ import annotations

import json
import math

import numpy as np

TEST_PREFIX = "test/"  # the held-out test of summary.json, logged once at step = generations


def scalar(value) -> float | None:
    """A cell as a float (bools as 0/1), or None for text, lists, empty cells and NaN-free misses."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):  # a cell read back from metrics.csv
        if value in ("true", "false", "True", "False"):
            return float(value.lower() == "true")
        try:
            return float(value)
        except ValueError:
            return None
    return None


def scalars(flat: dict) -> dict[str, float]:
    """Every numeric cell of a flat metrics row (text cells such as pop<i>_label and JSON lists are left
    out)."""
    out = {}
    for key, value in flat.items():
        v = scalar(value)
        if v is not None and not math.isnan(v):
            out[key] = v
    return out


def params(config: dict, prefix: str = "") -> dict[str, str]:
    """The resolved config as flat `a.b.c` -> text parameters (lists and empty dicts as JSON)."""
    out = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            out.update(params(value, name + "."))
        else:
            out[name] = json.dumps(value) if isinstance(value, (list, dict)) else str(value)
    return out


def test_scalars(summary: dict) -> dict[str, float]:
    """summary.json's held-out test (fitness, capture fitness, ...) as `test/<name>` scalars."""
    test = summary.get("test") or {}
    return {
        TEST_PREFIX + k: float(v)
        for k, v in test.items()
        if scalar(v) is not None and not isinstance(v, list)
    }
