"""`cone-mj-report SWEEP_DIR [--out DIR]`: runs -> report.md (tables, Sect. 4.5 tests, figures), tidy CSVs.

The report is built in a temporary directory next to `--out` and renamed into place, so a failure leaves
nothing half-written; bad input ends with one line `cone-mj-report: error: ...` and exit code 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import os
import shutil
import sys
import tempfile
from pathlib import Path

import pandas as pd

from cone_mj.analysis import figures, screen
from cone_mj.analysis.baselines import BASELINES, baseline_rows
from cone_mj.analysis.drift import drift_lines, drift_summary
from cone_mj.analysis.results import LoadError, Runs, find_runs, load_runs
from cone_mj.analysis.sections import (
    FIG14,
    FIG15,
    behaviour_section,
    context_keys,
    families,
    idle_section,
    regulation_section,
    runs_section,
    stats_section,
    tests_of,
)
from cone_mj.analysis.series import name_of, series_of
from cone_mj.analysis.teams import setup_of
from cone_mj.core import messages
from cone_mj.core.progress import bar

PROG = "cone-mj-report"
FRAMES = ("runs", "generations", "populations")


def _figures(runs: Runs, figdir: Path, context: list[str], scored: Runs | None = None) -> list[str]:
    """Every figure of the report; markdown lines embedding them (`scored`: the runs with the baselines'
    rows)."""
    lines = ["## Figures\n"]
    done = (scored or runs).complete.copy()
    gens, pops = runs.generations.copy(), runs.populations.copy()
    for frame in (gens, pops, done):
        frame["series"] = series_of(frame, context)
    order = [m for m in FIG14 + FIG15 if m in set(runs.runs["method"])]
    order += [m for m in dict.fromkeys(runs.runs["method"]) if m not in order]
    order += [b for b in BASELINES if b not in order]
    series = sorted(set(gens["series"]) | set(done["series"]), key=lambda s: (order.index(name_of(s)), s))
    jobs = []
    for task in dict.fromkeys(runs.runs["task_tag"]):
        g, p = gens[gens["task_tag"] == task], pops[pops["task_tag"] == task]
        if not g.empty:
            jobs.append(
                (
                    f"learning curves, {task}",
                    f"curves_{task}.png",
                    lambda path, g=g, task=task: figures.learning_curves(g, path, series, task, by="series"),
                )
            )
        if not p.empty:
            jobs.append(
                (
                    f"S and behaviour labels of the populations' fittest controllers, {task}",
                    f"composition_{task}.png",
                    lambda path, p=p, task=task: figures.composition(p, path, series, task, by="series"),
                )
            )
    methods = list(dict.fromkeys(done["method"]))
    present = [b for b in BASELINES if b in methods]
    for name, family in families([m for m in methods if m not in BASELINES]):
        shown = family + (present if name == "fig14" else [])
        data = done[done["method"].isin(shown)]
        if "test_capture_fitness" not in data or data["test_capture_fitness"].isna().all():
            continue
        fam_series = [s for s in series if name_of(s) in shown]
        table_ = tests_of(data, shown, [], "test_capture_fitness", group="series", within=["task_tag"])[0]
        pairs = tests_of(
            data[data["method"].isin(family)],
            family,
            [],
            "test_capture_fitness",
            group="series",
            within=["task_tag"],
        )[1]
        paper = "Fig. 14" if name == "fig14" else "Fig. 15"
        title = (
            f"{paper}-style: held-out capture fitness of each run's fittest team\n"
            "mean and sd over runs; * = significantly above every other (t-test, Bonferroni)"
        )
        jobs.append(
            (
                f"{paper}-style bars ({', '.join(family)})",
                f"{name}.png",
                lambda path, t=table_, pr=pairs, s=fam_series, title=title: figures.bars(
                    t,
                    pr,
                    s,
                    path,
                    "iterations immobilized per epoch",
                    title,
                    by="series",
                    baselines=BASELINES,
                ),
            )
        )
    for caption, filename, make in bar(jobs, "figures"):
        make(figdir / filename)
        lines += [f"\n**{caption}**\n\n![{caption}](figures/{filename})\n"]
    return lines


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
    left += screen.unreadable_teams(
        runs
    )  # a damaged or foreign best_team.npz: the run is left out, not the report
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
    body += _figures(runs, figdir, context, scored)
    (out / "report.md").write_text("".join(body))
    drift = drift_summary(runs.runs)
    if drift:
        messages.warning(f"{drift} (listed at the top of report.md)", PROG)


# -- the command ----------------------------------------------------------------------------------------
class ReportError(ValueError):
    """Bad input to the report command (one line)."""


def _target(out: Path) -> Path:
    """Check that `out` may be written (its parent is a directory; it is not a file or a foreign
    directory)."""
    out = out.absolute()
    if out.exists() and not out.is_dir():
        raise ReportError(f"--out {out}: it exists and is not a directory")
    if out.is_dir() and any(out.iterdir()) and not (out / "report.md").is_file():
        raise ReportError(f"--out {out}: it exists and holds something other than a report")
    if out.parent.exists() and not out.parent.is_dir():
        raise ReportError(f"--out {out}: {out.parent} is not a directory")
    if not out.parent.is_dir():
        raise ReportError(f"--out {out}: its parent directory {out.parent} does not exist")
    return out


def write_report(
    source: str | Path, out: str | Path | None = None, behaviour: bool = True, baselines: bool = True
) -> Path:
    """Load the runs under `source` and write the report to `out` (default SOURCE/report) atomically."""
    find_runs(source)  # a source with no runs is the first thing to tell
    default = Path(source) / "report" if Path(source).is_dir() else Path("report")
    out = _target(Path(out) if out is not None else default)
    try:  # the scratch directory next to --out is also the check that it can be written
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    except OSError as e:
        raise ReportError(f"--out {out}: cannot write in {out.parent}: {e.strerror}") from None
    old = None
    try:
        left: list[tuple[str, str]] = []
        runs = load_runs(source, progress=True, on_error=lambda d, why: left.append((str(d), why)))
        build(runs, tmp, str(source), behaviour, baselines, left)
        if out.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old.", dir=out.parent))
            os.replace(out, old / out.name)
        os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if old is not None and (old / out.name).exists() and not out.exists():
            os.replace(old / out.name, out)
        raise
    finally:
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    return out


def main(argv: list[str] | None = None) -> int:
    """The command line; exit 0 with the report's path, 2 with one line on bad input."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Turn cone_mj runs (a sweep directory, a run "
        "directory or a glob) into report.md, figures and tidy CSVs.",
    )
    parser.add_argument(
        "source", metavar="SWEEP_DIR", help="a directory of runs (searched recursively) or a glob"
    )
    parser.add_argument(
        "--out",
        default=None,
        help="where to write the report (default SWEEP_DIR/report; ./report for a glob)",
    )
    parser.add_argument(
        "--no-baselines",
        action="store_true",
        help="skip the heuristic and random teams (they are evaluated on every run's held-out lifetimes)",
    )
    parser.add_argument(
        "--no-behaviour",
        action="store_true",
        help="skip the role and lesion tables (they replay every complete run's best team)",
    )
    args = parser.parse_args(argv)
    try:
        out = write_report(
            args.source, args.out, behaviour=not args.no_behaviour, baselines=not args.no_baselines
        )
    except (LoadError, ReportError) as e:
        messages.error(str(e), PROG)
        return 2
    print(f"{PROG}: wrote {out / 'report.md'}")
    return 0
