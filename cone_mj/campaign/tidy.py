"""Run folders rebuilt from a report's tidy CSVs, for a campaign whose run directories are gone.

Each row of runs.csv becomes `<into>/<run>/` with config.yaml (composed from the run's overrides, today's
defaults, checked against the row's identity columns), metrics.csv (generations.csv plus populations.csv in
metrics' wide form), summary.json and versions.json (from the row), .hydra/overrides.yaml, and
RECONSTRUCTED.md saying so. No best team survives in tidy data: such runs are left out of the role and lesion
tables, and nothing else needs one.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd
import yaml

from cone_mj import rundir
from cone_mj.analysis.identity import METHOD_PARAMS, RESULT_COLUMNS, result_columns
from cone_mj.analysis.results import ID_COLUMNS
from cone_mj.rundir.files import OVERRIDES, RECONSTRUCTED
from cone_mj.tasks.registry import selectors

# summary.json's nested blocks, flattened as <group>_<key> in runs.csv
_GROUPS = ("test", "versions", "render")
_POP_VALUES = ("best_fitness", "S", "label", "specialized")


# top-level config keys a command line may set, beside the identity columns
_TOP = {"workers", "render", "eval"}


def _is_override(column: str) -> bool:
    """A runs.csv column that holds a command-line override (e.g. protocol.arena_side, workers)."""
    return column not in ID_COLUMNS and ("." in column or column in _TOP)


def _plain(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return None
    return v.item() if hasattr(v, "item") else v


def _overrides(row: pd.Series, columns) -> list[str]:
    out = [f"method={row['method']}", f"protocol={row['protocol']}", f"seed={int(row['seed'])}"]
    if row["task"] != "pursuit":
        out.append(f"task={row['task']}")
    from cone_mj.resolve.config_schema import TaskConfig

    # a selector at the schema's default for the schema's default task is not an override
    default = TaskConfig()
    for key in selectors():
        if _plain(row.get(key)) is not None and not (
            row["task"] == default.name and getattr(default, key, None) == int(row[key])
        ):
            out.append(f"task.{key}={int(row[key])}")
    for c in columns:
        v = _plain(row[c])
        if _is_override(c) and v is not None:
            force = "++" if c.startswith(METHOD_PARAMS) else ""  # a parameter conf/method may not name
            out.append(f"{force}{c}={str(v).lower() if isinstance(v, bool) else v}")
    return out


def _config(overrides: list[str]) -> dict:
    from cone_mj.experiment.cli import compose
    from cone_mj.resolve.config_schema import to_plain

    return to_plain(compose(overrides))


def _summary(row: pd.Series, source: str) -> dict:
    flat = {k: _plain(v) for k, v in row.items() if k not in ID_COLUMNS and "." not in k}
    out = {k: v for k, v in flat.items() if not any(k.startswith(g + "_") for g in _GROUPS)}
    for g in _GROUPS:
        block = {k[len(g) + 1 :]: v for k, v in flat.items() if k.startswith(g + "_")}
        if block:
            out[g] = block
    out["reconstructed_from"] = source
    return out


def _metrics(gens: pd.DataFrame, pops: pd.DataFrame) -> pd.DataFrame:
    skip = [c for c in gens.columns if c in ID_COLUMNS or _is_override(c)]
    wide = gens.drop(columns=skip).set_index("generation")
    for (i,), part in pops.groupby(["population"], sort=True):
        part = part.set_index("generation")
        for v in _POP_VALUES:
            if v in part:
                wide[f"pop{int(i)}_{v}"] = part[v]
    return wide.reset_index()


def from_tidy(report_dir: str | Path, into: str | Path) -> list[Path]:
    """Rebuild one folder per run of `report_dir`'s runs.csv under `into`; the folders written."""
    report_dir, into = Path(report_dir), Path(into)
    runs = pd.read_csv(report_dir / "runs.csv")
    gens = pd.read_csv(report_dir / "generations.csv")
    pops = pd.read_csv(report_dir / "populations.csv")
    source = f"{report_dir.as_posix()}/runs.csv"
    written = []
    for _, row in runs.iterrows():
        run = into / row["run"]
        if run.exists():
            raise ValueError(f"{run} already exists: rebuild into an empty folder")
        overrides = _overrides(row, runs.columns)
        config = _config(overrides)
        # a method parameter the row does not name was none of its run's (a runs.csv from before MESP's
        # credit was named reads as focal), whatever conf/method gives today
        params = config["method"].get("params") or {}
        config["method"]["params"] = {k: v for k, v in params.items() if _plain(row.get(METHOD_PARAMS + k))}
        got = {**result_columns(config), **{s: config["task"].get(s) for s in selectors()}}
        # the rebuilt run must read back with its row's identity: every result column, the task's selectors
        # too
        for k in dict.fromkeys((*RESULT_COLUMNS, *(s for s in selectors() if s in row))):
            if _plain(row[k]) != got[k] and not (isinstance(got[k], float) and math.isclose(got[k], row[k])):
                raise ValueError(
                    f"{row['run']}: today's config gives {k}={got[k]!r}, the tidy row {row[k]!r}"
                )
        (run / OVERRIDES).parent.mkdir(parents=True)
        (run / rundir.CONFIG).write_text(yaml.safe_dump(config, sort_keys=False))
        (run / OVERRIDES).write_text(yaml.safe_dump(overrides))
        metrics = _metrics(gens[gens["run"] == row["run"]], pops[pops["run"] == row["run"]])
        metrics.to_csv(run / rundir.METRICS, index=False)
        summary = _summary(row, source)
        (run / rundir.SUMMARY).write_text(json.dumps(summary, indent=1) + "\n")
        (run / rundir.VERSIONS).write_text(json.dumps(summary.get("versions", {}), indent=1) + "\n")
        (run / RECONSTRUCTED).write_text(
            f"Rebuilt from {source} (and its generations.csv, populations.csv) by cone_mj.campaign.tidy: "
            f"the run directory itself is gone. {rundir.CONFIG} is today's composition of the overrides in "
            f"{OVERRIDES}; no {rundir.BEST_TEAM} survives.\n"
        )
        written.append(run)
    return written
