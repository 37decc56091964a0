"""The report written into a directory: the runs screened, the tidy frames as CSV (and parquet), the
sections and figures of report.md; `build` is what the command runs inside its scratch directory."""

from __future__ import annotations

import dataclasses
import datetime as _dt
import sys
from pathlib import Path

import pandas as pd

from cone_mj.analysis import screen
from cone_mj.analysis.baselines import baseline_rows
from cone_mj.analysis.discovery import LoadError
from cone_mj.analysis.drift import drift_lines, drift_summary
from cone_mj.analysis.report_figures import figures_section
from cone_mj.analysis.results import Runs
from cone_mj.analysis.sections import (
    behaviour_section,
    context_keys,
    idle_section,
    regulation_section,
    runs_section,
    stats_section,
)
from cone_mj.analysis.teams import setup_of
from cone_mj.core import messages

PROG = "cone-mj-report"
FRAMES = ("runs", "generations", "populations")


def _parquet(runs: Runs, out: Path) -> None:
    """The tidy frames as parquet too, when pyarrow is installed (it is optional; CSV is always written)."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return
    for name in FRAMES:
        try:
            getattr(runs, name).to_parquet(out / f"{name}.parquet", index=False)
        except (ValueError, TypeError, pyarrow.ArrowException) as e:
            (out / f"{name}.parquet").unlink(missing_ok=True)
            print(f"{PROG}: {name}.parquet skipped ({e}); {name}.csv has the data", file=sys.stderr)


def _csv(frame: pd.DataFrame, file: Path) -> None:
    """One tidy CSV, its `path` column relative to the working directory where under it (a report made from a
    repository's root names its runs as the repository does, the same on every machine)."""
    if "path" in frame.columns:
        here = Path.cwd().resolve()
        frame = frame.assign(path=frame["path"].map(lambda p: _relative(p, here)))
    frame.to_csv(file, index=False)


def _relative(path, here: Path):
    if not isinstance(path, str) or not path:
        return path
    try:
        return str(Path(path).resolve().relative_to(here))
    except ValueError:  # outside the working directory: as found
        return path


def _with_baselines(runs: Runs, context: list[str], out: Path) -> Runs:
    """The runs frame with the heuristic and random teams' rows (baselines.csv), for the tables and Fig.
    14."""
    rows = baseline_rows(runs.runs, context, setup_of)
    _csv(rows, out / "baselines.csv")
    if rows.empty:
        return runs
    frame = pd.concat([runs.runs, rows], ignore_index=True)
    frame["complete"] = frame["complete"].astype(bool)
    return dataclasses.replace(runs, runs=frame)


def build(
    runs: Runs,
    out: Path,
    source: str,
    behaviour: bool = True,
    baselines: bool = True,
    left: list[tuple[str, str]] | None = None,
) -> None:
    """Write report.md, the tidy CSVs (parquet too when pyarrow is installed) and figures/ into `out`; `left`:
    runs already left out (path, why), to which runs missing a file and repeated runs are added."""
    figdir = out / "figures"
    figdir.mkdir(parents=True)
    left = list(left or [])
    left += screen.missing_files(runs)
    runs = screen.without(runs, [p for p, _ in left])
    # a damaged or foreign best_team.npz: the run is left out, not the report
    left += screen.unreadable_teams(runs)
    runs = screen.without(runs, [p for p, _ in left])
    if runs.runs.empty:  # nothing left to report: the (first) reason is the one line
        raise LoadError(f"{source}: none of its runs can be reported; {left[0][0]}: {left[0][1]}")
    context = context_keys(runs)
    repeated = screen.duplicates(runs, context)
    runs, left = screen.without(runs, [p for p, _ in repeated]), left + repeated
    for path, why in left:
        messages.warning(f"left out {path}: {why}", PROG)
    for name in FRAMES:
        _csv(getattr(runs, name), out / f"{name}.csv")
    _parquet(runs, out)
    scored = _with_baselines(runs, context, out) if baselines else runs
    stats_lines, stats_csvs = stats_section(scored, context)
    idle_lines, idle_csvs = idle_section(runs, context)
    regulation_lines, regulation_csvs = regulation_section(runs, context)
    behaviour_lines, behaviour_csvs = behaviour_section(runs, context) if behaviour else ([], {})
    for filename, frame in {**stats_csvs, **idle_csvs, **regulation_csvs, **behaviour_csvs}.items():
        _csv(frame, out / filename)
    done, total = int(runs.runs["complete"].sum()), len(runs.runs)
    head = [
        f"# cone_mj report: {source}\n\n",
        f"Made {_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%d %H:%M UTC')} by `{PROG}`. {total} runs, {done} "
        f"complete. Methods: {', '.join(dict.fromkeys(runs.runs['method']))}. Tasks: "
        f"{', '.join(map(str, dict.fromkeys(runs.runs['task_tag'])))}. Protocols: "
        f"{', '.join(map(str, dict.fromkeys(runs.runs['protocol'])))}. Swept: "
        f"{', '.join(runs.swept) or 'nothing'}"
        f"{'; data sets split by ' + ', '.join(context) if context else ''}.\n\n"
        "Tidy data: `runs.csv`, `generations.csv`, `populations.csv` (columns: docs/experiments.md); "
        "every table below is also a CSV here.\n\n",
    ]
    body = (
        head
        + screen.left_out_lines(left)
        + drift_lines(runs.runs)
        + runs_section(scored)
        + ["\n"]
        + stats_lines
        + ["\n"]
        + idle_lines
        + ["\n"]
    )
    body += regulation_lines + ["\n"]
    body += behaviour_lines + ["\n"]
    body += figures_section(runs, figdir, context, scored)
    (out / "report.md").write_text("".join(body))
    drift = drift_summary(runs.runs)
    if drift:
        messages.warning(f"{drift} (listed at the top of report.md)", PROG)
