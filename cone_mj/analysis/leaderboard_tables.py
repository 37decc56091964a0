"""The leaderboard's rows: per task (protocol and task tag) one row per method and setting over its runs' best
teams held out (IQM [95 % CI] by inference.iqm_interval, mean and sd by stats.describe, as the report), with
compute and seeds; the heuristic and random teams as the report scores them (baselines.baseline_rows)."""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from cone_mj.analysis import stats
from cone_mj.analysis.baselines import baseline_rows
from cone_mj.analysis.identity import method_param
from cone_mj.analysis.results import Runs
from cone_mj.analysis.run_frames import run_config
from cone_mj.analysis.teams import setup_of

VALUE = "test_capture_fitness"  # the paper's fitness of each run's best team on its 10 held-out lifetimes
BENCHMARK = ("lab-team2", "lab-val3", "search-team2")  # issue 39's tasks, the default board
# issue 39's outside algorithms: a "not run yet" row on each benchmark task until a run of theirs is in
PLANNED = {task: ("cmaes", "ippo") for task in BENCHMARK}
EVALUATIONS = "team evaluations"


class LeaderboardError(ValueError):
    """Bad input to the leaderboard (one line)."""


def task_of(protocol, task_tag) -> str:
    """The leaderboard's name of a task: `<protocol>-<task tag>` (lab-team2, lab-val3, search-team2)."""
    return f"{protocol}-{task_tag}"


def _flat(node: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in node.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        elif not isinstance(v, list):
            out[f"{prefix}{k}"] = v
    return out


@functools.cache
def _preset(protocol: str) -> dict:
    """conf/protocol/<protocol>.yaml's values, flattened ({} for a protocol cone_mj does not ship)."""
    from cone_mj.core.paths import conf_dir

    path = conf_dir() / "protocol" / f"{protocol}.yaml"
    return _flat(yaml.safe_load(path.read_text()) or {}) if path.is_file() else {}


@functools.cache
def _method_preset(method: str) -> dict:
    """conf/method/<method>.yaml's params, an outside algorithm's cone_mj ships (IPPO's) its defaults, {} for
    a method cone_mj does not ship."""
    from cone_mj.core.outside_presets import PRESETS
    from cone_mj.core.paths import conf_dir

    path = conf_dir() / "method" / f"{method}.yaml"
    if not path.is_file():
        return dict(PRESETS.get(method, {}))
    return dict((yaml.safe_load(path.read_text()) or {}).get("params") or {})


def settings(config: dict) -> dict:
    """What sets a run apart from its method at its presets: the method parameters it used that differ from
    conf/method/<name>.yaml's (a run whose config names no credit used focal), a population size, and the
    protocol values (and a top-level idle_exclusion) that differ from conf/protocol/<name>.yaml."""
    method, protocol = config["method"], config["protocol"]
    given, preset = method.get("params") or {}, _method_preset(method["name"])
    used = {k: method_param(config, k) for k in sorted({*given, *preset})}
    out = {
        k: v for k, v in used.items() if (k in given or v is not None) and (k not in preset or preset[k] != v)
    }
    if method.get("population_size") is not None:
        out["population_size"] = method["population_size"]
    preset = _preset(protocol["name"])
    out.update({k: v for k, v in _flat(protocol).items() if k in preset and preset[k] != v})
    idle = config.get("idle_exclusion")
    if idle is not None and idle != preset.get("idle_exclusion"):
        out["idle_exclusion"] = idle
    return out


def _text(extra: dict) -> str:
    return ", ".join(f"{k}={v}" for k, v in extra.items())


def _facts(path: str, wall: float, seconds: dict) -> dict:
    """A run's settings, compute (an outside run's `outside.budget`, else its evaluations) and cores."""
    config = run_config(Path(path))
    outside = config.get("outside") if isinstance(config.get("outside"), dict) else {}
    workers = config.get("workers")
    cores = max(int(workers), 1) if isinstance(workers, int) and not isinstance(workers, bool) else None
    wall = wall if wall == wall else seconds.get(path, math.nan)  # summary.json, else metrics.csv seconds
    return {
        "settings": settings(config),
        "kind": "outside" if outside else "run",
        "budget": outside.get("budget"),
        "compute_unit": (outside.get("budget_unit") if "budget" in outside else None) or EVALUATIONS,
        "reference_method": outside.get("reference_method") or "",
        "core_hours": wall * (cores or 1) / 3600,
        "cores_recorded": cores is not None,
    }


def scored_runs(runs: Runs) -> tuple[pd.DataFrame, list[tuple[str, str]]]:
    """The complete runs with a held-out test, each with its task, settings and compute; and the runs left out
    as repeats of an earlier one of the same method, setting, task and seed (path, the earlier one's path)."""
    frame = runs.runs
    frame = frame[frame["complete"].astype(bool) & frame.get(VALUE, pd.Series(index=frame.index)).notna()]
    gens = runs.generations
    seconds = gens.groupby("path")["seconds"].sum().to_dict() if "seconds" in gens else {}
    walls = frame.get("wall_seconds", pd.Series(np.nan, index=frame.index)).astype(float)
    facts = pd.DataFrame(
        [_facts(p, w, seconds) for p, w in zip(frame["path"], walls, strict=True)], index=frame.index
    )
    frame = pd.concat([frame.drop(columns=[c for c in facts if c in frame]), facts], axis=1)
    frame["board"] = [task_of(p, t) for p, t in zip(frame["protocol"], frame["task_tag"], strict=True)]
    frame["label"] = frame["method"]
    for _, group in frame.groupby("board", sort=False):  # what all of a task's runs share is its caption
        common = _common(list(group["settings"]))
        frame.loc[group.index, "label"] = [
            f"{m} ({_text(e)})" if e else m
            for m, e in zip(group["method"], [_minus(s, common) for s in group["settings"]], strict=True)
        ]
    first = frame.groupby(["board", "label", "seed"], sort=False)["path"].transform("first")
    repeats = frame["path"] != first
    return frame[~repeats], list(zip(frame.loc[repeats, "path"], first[repeats], strict=True))


def _common(all_settings: list[dict]) -> dict:
    first, rest = all_settings[0], all_settings[1:]
    return {k: v for k, v in first.items() if all(k in s and s[k] == v for s in rest)}


def _minus(extra: dict, common: dict) -> dict:
    return {k: v for k, v in extra.items() if k not in common}


def caption(frame: pd.DataFrame, board: str) -> dict:
    """A task's protocol, task and selector, and the settings every one of its runs shares."""
    group = frame[frame["board"] == board]
    first = group.iloc[0]
    selector = {c: int(first[c]) for c in ("team_type", "task_id") if c in group and pd.notna(first[c])}
    return {
        "task": board,
        "protocol": first["protocol"],
        "task_tag": first["task_tag"],
        "family": first["task"],
        **selector,
        "settings": _text(_common(list(group["settings"]))),
    }


def baselines_of(frame: pd.DataFrame, board: str) -> pd.DataFrame:
    """The heuristic and random teams on each seed's held-out lifetimes of a task (the first built-in run of
    that seed gives the settings); an outside run's config need not build a Setup, so it gives none."""
    group = frame[(frame["board"] == board) & (frame["kind"] == "run")]
    if group.empty:
        return group
    rows = baseline_rows(group, [], setup_of).drop_duplicates(["method", "seed"])
    rows["board"], rows["label"], rows["settings"] = board, rows["method"], [{}] * len(rows)
    return rows.assign(kind="baseline", budget=None, compute_unit="", reference_method="", core_hours=np.nan)


def _seeds(seeds) -> str:
    """0-4, or 0, 2, 5: the run seeds, runs of consecutive ones as ranges."""
    out, values = [], sorted(int(s) for s in seeds)
    for s in values:
        if out and s == out[-1][1] + 1:
            out[-1][1] = s
        else:
            out.append([s, s])
    return ", ".join(f"{a}-{b}" if b > a else f"{a}" for a, b in out)


def _num(v) -> float | None:
    return None if v is None or v != v else float(v)


def rows_of(frame: pd.DataFrame, board: str, planned: dict = PLANNED) -> list[dict]:
    """A task's rows, best IQM first (then mean, then name), and a "not run yet" row for each planned
    method with no run there."""
    group = frame[frame["board"] == board]
    described = stats.describe(group, VALUE, ["label"]).set_index("label")
    rows = []
    for label, runs in group.groupby("label", sort=False):
        evaluations = runs.get("evaluations", pd.Series(np.nan, index=runs.index))
        d, budget = described.loc[label], runs["budget"].where(runs["budget"].notna(), evaluations)
        kind = runs["kind"].iloc[0]
        base = kind == "baseline"
        rows.append(
            {
                "task": board,
                "entry": label,
                "method": runs["method"].iloc[0],
                "settings": _text(runs["settings"].iloc[0]),
                "status": kind,
                "n": int(d["n"]),
                "seeds": _seeds(runs["seed"]),
                **{k: _num(d[k]) for k in ("iqm", "iqm_low", "iqm_high", "mean", "sd")},
                "lifetimes_with_capture": int(runs["test_lifetimes_with_capture"].sum()),
                "lifetimes": int(runs["test_lifetimes"].sum()),
                "compute": None if base else _num(budget.astype(float).mean()),
                "compute_unit": "" if base else runs["compute_unit"].iloc[0],
                "reference_method": runs["reference_method"].iloc[0],
                "core_hours": None if base else _num(runs["core_hours"].mean()),
                "core_hours_total": None if base else _num(runs["core_hours"].sum()),
                "cores_recorded": None if base else bool(runs["cores_recorded"].all()),
            }
        )
    rows.sort(key=lambda r: (-(r["iqm"] if r["iqm"] is not None else -math.inf), -r["mean"], r["entry"]))
    for rank, row in enumerate(rows, start=1):
        row["rank"] = rank
    have = {r["method"] for r in rows}
    for method in [m for m in planned.get(board, ()) if m not in have]:
        rows.append({"task": board, "entry": method, "method": method, "status": "not run yet"})
    return rows
