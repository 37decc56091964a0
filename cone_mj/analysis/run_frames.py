"""One run directory read: its config, command-line overrides, metrics.csv and summary.json as the run's row
and its generation and population frames (the pieces load_runs puts together); LoadError names a bad file."""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import pandas as pd
import yaml

from cone_mj.analysis.discovery import LoadError
from cone_mj.analysis.identity import result_columns
from cone_mj.core.checks import one_line
from cone_mj.rundir.files import CONFIG, METRICS, OVERRIDES, SUMMARY

REQUIRED_METRICS = (
    "generation",
    "best_fitness",
    "mean_fitness",
    "max_capture_fitness",
    "mean_capture_fitness",
)
_POP = re.compile(r"pop(\d+)_(.+)")
_SKIP_SUMMARY = {
    "run_dir",
    "files",
    "method",
    "task",
    "protocol",
    "prey",
    "seed",
    "idle_exclusion",
    "approach_weight",
    "approach_rule",
    "physics",
}


def _yaml(path: Path):
    try:
        return yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise LoadError(f"{path} is damaged: {one_line(e)}") from None


def run_config(run_dir: Path) -> dict:
    """A run directory's config.yaml as written; LoadError (one line) when it lacks what names the run
    (method, task, protocol, seed)."""
    data = _yaml(run_dir / CONFIG)
    need = {"method": "name", "task": "name", "protocol": "name"}
    if (
        not isinstance(data, dict)
        or "seed" not in data
        or any(not isinstance(data.get(k), dict) or sub not in data[k] for k, sub in need.items())
    ):
        raise LoadError(
            f"{run_dir / CONFIG} is not a config of this cone_mj version "
            "(it needs method.name, task.name, protocol.name and seed)"
        )
    return data


def config_value(config: dict, dotted: str):
    """The config value at a dotted key (a group's dict gives its name), None when absent."""
    node = config
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node.get("name") if isinstance(node, dict) else node


def overrides(run_dir: Path) -> dict[str, str]:
    """The keys given on the command line of a run (Hydra's .hydra/overrides.yaml, without +/~) and their
    text."""
    path = run_dir / OVERRIDES
    items = _yaml(path) if path.is_file() else []
    if not isinstance(items, list):
        raise LoadError(f"{path} is damaged: it is not a list of overrides")
    pairs = [str(o).partition("=") for o in items]
    return {k.lstrip("+~"): v for k, sep, v in pairs if sep}


def identity_columns(run_dir: Path, config: dict, complete: bool) -> dict:
    """The identity columns of a run (results.ID_COLUMNS): where it lies and its result keys
    (analysis/identity.py)."""
    parent = run_dir.parent
    return {
        "run": run_dir.name,
        "sweep": parent.name if parent.parent.name == "multirun" else "",
        **result_columns(config),
        "complete": complete,
        "path": str(run_dir),
    }


def _metrics(run_dir: Path, complete: bool) -> pd.DataFrame:
    """metrics.csv; a run killed while writing (no summary.json) may end in half a line, which is dropped."""
    path = run_dir / METRICS
    if not path.is_file():
        return pd.DataFrame({c: pd.Series(dtype=float) for c in REQUIRED_METRICS})
    try:
        text = path.read_text()
        if not complete and text and not text.endswith("\n"):
            text = text[: text.rfind("\n") + 1]
        frame = pd.read_csv(
            io.StringIO(text), keep_default_na=False, na_values=[""], dtype_backend="numpy_nullable"
        )
    except (pd.errors.ParserError, UnicodeDecodeError, OSError) as e:
        raise LoadError(f"{path} is damaged: {one_line(e)}") from None
    except pd.errors.EmptyDataError:
        raise LoadError(f"{path} is damaged: it is empty (not even a header)") from None
    missing = [c for c in REQUIRED_METRICS if c not in frame.columns]
    if missing:
        raise LoadError(
            f"{path} is not a metrics file of this cone_mj version: it lacks {', '.join(missing)}"
        )
    for c in REQUIRED_METRICS:
        if not pd.api.types.is_numeric_dtype(frame[c]):
            raise LoadError(f"{path} is damaged: column {c} holds values that are not numbers")
    return _plain_dtypes(frame)


def _plain_dtypes(frame: pd.DataFrame) -> pd.DataFrame:
    """true/false cells as booleans, nullable numbers as floats or ints, text as object (CSV round-trips)."""
    out = {}
    for c in frame.columns:
        s = frame[c]
        values = set(s.dropna().astype(str).str.lower())
        if values and values <= {"true", "false"}:
            out[c] = s.astype(str).str.lower().map({"true": True, "false": False}).where(s.notna())
        elif pd.api.types.is_integer_dtype(s) and not s.isna().any():
            out[c] = s.astype("int64")
        elif pd.api.types.is_numeric_dtype(s) and not pd.api.types.is_bool_dtype(s):
            out[c] = s.astype("float64")
        else:
            out[c] = s.astype(object).where(s.notna(), None)
    return pd.DataFrame(out, index=frame.index)


def _summary(run_dir: Path) -> dict | None:
    path = run_dir / SUMMARY
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise LoadError(f"{path} is damaged: {e}") from None
    if not isinstance(data, dict) or "best_fitness" not in data:
        raise LoadError(f"{path} is not a summary of this cone_mj version (no best_fitness)")
    flat = {}
    for key, value in data.items():
        if key in _SKIP_SUMMARY:
            continue
        if isinstance(value, dict):
            flat.update({f"{key}_{k}": v for k, v in value.items() if not isinstance(v, (dict, list))})
        elif not isinstance(value, list):
            flat[key] = value
    return flat


def _from_metrics(metrics: pd.DataFrame, config: dict) -> dict:
    """Summary numbers of a run without summary.json, from the generations it finished."""
    planned = {"generations": config["protocol"].get("generations")}
    if metrics.empty:
        return {**planned, "generations_done": 0}
    best = metrics["best_fitness"]
    return {
        **planned,
        "generations_done": len(metrics),
        "best_fitness": float(best.max()),
        "best_generation": int(metrics["generation"][best.idxmax()]),
        "max_capture_fitness": float(metrics["max_capture_fitness"].max()),
    }


def _split(metrics: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """metrics.csv as (generation columns, long per-population frame)."""
    pops = {c: _POP.fullmatch(c) for c in metrics.columns}
    wide = metrics[[c for c, m in pops.items() if not m]]
    indices = sorted({int(m.group(1)) for m in pops.values() if m})
    order = [m.group(2) for m in pops.values() if m]
    names = sorted(set(order), key=order.index)
    parts = []
    for i in indices:
        part = pd.DataFrame({"generation": metrics["generation"], "population": i})
        for n in names:
            col = f"pop{i}_{n}"
            part[n] = metrics[col] if col in metrics.columns else None
        parts.append(part)
    long = (
        pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=["generation", "population"])
    )
    return wide, long.sort_values(["generation", "population"], kind="stable").reset_index(drop=True)


def read_run(run_dir: Path) -> tuple[dict, pd.DataFrame, pd.DataFrame, list[str], dict]:
    """A run's row, its generation and population frames (each row led by the identity columns), the keys
    given on its command line and its config."""
    config = run_config(run_dir)
    summary = _summary(run_dir)
    metrics = _metrics(run_dir, summary is not None)
    given = overrides(run_dir)
    # the method parameters its config records are given too (conf/method's credit is on no command line);
    # a structured one (an outside algorithm's dict of settings) is no setting a data set splits on
    params = config["method"].get("params") or {}
    scalar = [f"method.params.{k}" for k, v in params.items() if not isinstance(v, (dict, list))]
    keys = list(dict.fromkeys([*given, *scalar]))
    ident = identity_columns(run_dir, config, summary is not None)
    for k, text in given.items():  # the config's value; a key that is no config value (+experiment=) its text
        value = config_value(config, k)
        ident.setdefault(k, text if value is None and text not in ("null", "~") else value)
    row = {**ident, **(summary if summary is not None else _from_metrics(metrics, config))}
    wide, long = _split(metrics)

    def tag(frame: pd.DataFrame) -> pd.DataFrame:
        head = pd.DataFrame({k: [v] * len(frame) for k, v in ident.items()}, index=frame.index)
        return pd.concat([head, frame], axis=1)

    return row, tag(wide), tag(long), keys, config
