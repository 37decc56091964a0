"""Runs paired by construction, found from their configs and metrics (never declared): the same method (or
an ablation of it, as CONE-3 of CONE) and seed with the same starts (task, protocol, arena, population), one
of them possibly continued from the other."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cone_mj.evo.registry import methods
from cone_mj.rundir import METRICS
from cone_mj.rundir.metrics import WALL_COLUMNS

# the run-table columns that fix a run's starts: its initial population and its lifetimes' start positions
STARTS = ("method", "seed", "task_tag", "protocol", "protocol.arena_side", "population_size")
CONTINUED, SHARED_STARTS = "continued", "shared starts"


def base_method(name: str) -> str:
    """The method a registered ablation fixes parameters of (CONE-3 -> CONE), else the name itself: an
    ablation draws its initial population and lifetimes from the seed exactly as its method does."""
    entry = methods().get(str(name))
    return entry.cls.name if entry is not None and entry.fixed else str(name)


def _key(row: pd.Series, columns: list[str]) -> tuple:
    cell = {c: "" if pd.isna(row[c]) else str(row[c]) for c in columns}
    return tuple(base_method(cell[c]) if c == "method" else cell[c] for c in columns)


def _metrics(path) -> pd.DataFrame | None:
    file = Path(path) / METRICS if isinstance(path, str) and path else None
    if file is None or not file.is_file():
        return None
    frame = pd.read_csv(file)
    return frame.drop(columns=[c for c in WALL_COLUMNS if c in frame.columns])


def _same(x: pd.Series, y: pd.Series) -> bool:
    """Two metrics columns equal cell for cell (numbers as numbers, so 1 and 1.0 or true and True agree)."""
    nx, ny = pd.to_numeric(x, errors="coerce"), pd.to_numeric(y, errors="coerce")
    if nx.notna().equals(x.notna()) and ny.notna().equals(y.notna()):
        return bool(np.array_equal(nx.to_numpy(float), ny.to_numpy(float), equal_nan=True))
    return list(x.astype(str).str.lower()) == list(y.astype(str).str.lower())


def continued(path_a, path_b) -> bool:
    """Whether the shorter run's metrics.csv is the longer's first rows, every column but the wall times."""
    a, b = _metrics(path_a), _metrics(path_b)
    if a is None or b is None or a.empty or b.empty or len(a) == len(b):
        return False
    n, common = min(len(a), len(b)), [c for c in a.columns if c in b.columns]
    return "generation" in common and all(_same(a[c].iloc[:n], b[c].iloc[:n]) for c in common)


def pair(rows_a: pd.DataFrame, rows_b: pd.DataFrame, value: str) -> tuple[np.ndarray, np.ndarray, str] | None:
    """(a's values, b's values matched by seed, how they pair) when at least two runs of a and b share their
    starts (STARTS) and no run of a shares them with a run of its own; None when a and b are independent."""
    columns = [c for c in STARTS if c in rows_a.columns and c in rows_b.columns]
    if "method" not in columns or "seed" not in columns:
        return None
    keys_a = {_key(r, columns): r for _, r in rows_a.iterrows()}
    keys_b = {_key(r, columns): r for _, r in rows_b.iterrows()}
    if len(keys_a) < len(rows_a) or len(keys_b) < len(rows_b):
        return None  # two runs of one side share their starts: not a pairing by seed
    common = [k for k in keys_a if k in keys_b]
    if len(common) < 2:
        return None
    ra, rb = [keys_a[k] for k in common], [keys_b[k] for k in common]
    paths = [(x.get("path"), y.get("path")) for x, y in zip(ra, rb, strict=True)]
    kind = CONTINUED if all(continued(p, q) for p, q in paths) else SHARED_STARTS
    return (np.array([float(x[value]) for x in ra]), np.array([float(y[value]) for y in rb]), kind)
