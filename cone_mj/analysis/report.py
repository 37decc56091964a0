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

from cone_mj.analysis import figures, screen, stats
from cone_mj.analysis.baselines import BASELINES, baseline_rows, baseline_tests
from cone_mj.analysis.drift import drift_lines, drift_summary
from cone_mj.analysis.progress import bar
from cone_mj.analysis.regulation import regulation_table
from cone_mj.analysis.results import LoadError, Runs, find_runs, load_runs, natural, plan_from

PROG = "cone-mj-report"
FIG14 = ("cne", "ccga", "mesp", "cone")  # Sect. 4.5; methods not named here join this family
FIG15 = ("cone", "cone-1", "cone-2", "cone-3", "cone-4")  # Sect. 4.6
# keys that tell data sets apart besides the task and the method (a varying one splits every test)
CONTEXT = ("protocol", "physics", "prey", "approach_weight", "idle_exclusion")
_NOT_CONTEXT = {"method", "seed", "task", "task.team_type", "task.task_id", "workers", "eval", "eval.workers",
                "experiment"}  # a preset sets only the axes of a sweep
VALUE_NAMES = {"test_capture_fitness": "held-out capture fitness of the run's best team (summary.json test)",
               "best_fitness": "best fitness of the run (the fitness that was selected on)"}  # fmt: skip
FRAMES = ("runs", "generations", "populations")


# -- markdown -------------------------------------------------------------------------------------------
def _cell(v) -> str:
    if v is None or (isinstance(v, float) and v != v):
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v).replace("|", "\\|")


def table(frame: pd.DataFrame, columns: list[str] | None = None) -> str:
    """A markdown table of `frame` (floats to 4 significant digits, booleans yes/no, NaN empty)."""
    columns = list(frame.columns) if columns is None else [c for c in columns if c in frame.columns]
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_cell(v) for v in row) + " |" for row in frame[columns].itertuples(index=False)]
    return "\n".join(lines) + "\n"


# -- what the runs hold -----------------------------------------------------------------------------------
def context_keys(runs: Runs) -> list[str]:
    """The keys besides task and method whose values differ between the runs (each splits the data sets)."""
    keys = list(CONTEXT) + [k for k in runs.overrides if k not in CONTEXT and k not in _NOT_CONTEXT]
    frame = runs.runs
    return [k for k in keys if k in frame and frame[k].astype(str).nunique() > 1]


def families(methods: list[str]) -> list[tuple[str, list[str]]]:
    """The method families compared among themselves: Fig. 14 (the four methods) and Fig. 15 (the ablations)."""
    out = []
    main = [m for m in FIG14 if m in methods] + [m for m in methods if m not in FIG14 + FIG15]
    ablations = [m for m in FIG15 if m in methods]
    if main:
        out.append(("fig14", main))
    if len(ablations) > 1 or (ablations and ablations != ["cone"]):
        out.append(("fig15", ablations))
    return out


def _series(frame: pd.DataFrame, context: list[str]) -> pd.Series:
    """Method plus the varying context (e.g. `cone [idle_exclusion=True]`), a line or bar per value."""
    if not context:
        return frame["method"].astype(str)
    extra = frame[context].astype(str).apply(lambda r: ", ".join(f"{k}={v}" for k, v in r.items()), axis=1)
    return frame["method"].astype(str) + " [" + extra + "]"


# -- sections -------------------------------------------------------------------------------------------
def _runs_section(runs: Runs) -> list[str]:
    cols = ["run", "method", "task_tag", "seed", *context_keys(runs), "complete", "generations_done",
            "best_fitness", "test_fitness", "test_capture_fitness", "test_lifetimes_with_capture", "wall_seconds"]  # fmt: skip
    out = ["## Runs\n\n", table(runs.runs, cols)]
    if not runs.incomplete.empty:
        out += ["\n**Incomplete runs** (no summary.json; listed here, left out of every test):\n"]
        out += [f"- `{r.path}` ({r.generations_done} of {r.generations} generations)\n"
                for r in runs.incomplete.itertuples()]  # fmt: skip
    return out


def _tests(runs: pd.DataFrame, family: list[str], context: list[str], value: str, group: str = "method",
           within: list[str] | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:  # fmt: skip
    """describe + pairwise tests of `value` among the runs of `family`, per task and context."""
    data = runs[runs["method"].isin(family)]
    within = ["task_tag", *context] if within is None else within
    described = stats.describe(data, value, [*within, group] if group not in within else within)
    if group == "method":  # keep describe's natural order of the data sets, methods in the family's order
        rank = described["method"].map(family.index)
        described = described.iloc[sorted(range(len(described)), key=lambda i: (
            [natural(v) for v in described.iloc[i][within]], rank.iloc[i]))].reset_index(drop=True)  # fmt: skip
    pairs = stats.compare(data, value, group=group, within=within, order=family if group == "method" else None)
    return described, pairs


def _stats_section(runs: Runs, context: list[str]) -> tuple[list[str], dict]:
    lines, csvs = ["## Statistics (Sect. 4.5)\n\n",
                   "Per team type (task) and method the fittest team of each complete run; mean and sd over runs; "
                   "KS test of each data set against a normal with its own mean and sd (`normal`: p >= 0.05); "
                   "independent t-tests between every pair of methods present, significant when p < 0.05 / the "
                   "number of pairs (Bonferroni, `threshold`); Mann-Whitney U at the same threshold; Cohen's d "
                   "(a - b over the pooled sd).\n"], {}  # fmt: skip
    methods = list(dict.fromkeys(runs.complete["method"]))
    present = [b for b in BASELINES if b in methods]
    for name, family in families([m for m in methods if m not in BASELINES]):
        for value in stats.VALUES:
            if value not in runs.runs:
                continue
            shown = family + (present if name == "fig14" else [])
            described = _tests(runs.runs, shown, context, value)[0]
            pairs = _tests(runs.runs, family, context, value)[1]
            csvs[f"stats_{name}_{value}.csv"], csvs[f"tests_{name}_{value}.csv"] = described, pairs
            lines += [f"\n### {name}: {', '.join(shown)}; {VALUE_NAMES.get(value, value)}\n\n", table(described)]
            if not pairs.empty:
                lines += ["\n", table(pairs)]
            else:
                lines += ["\n(no pair of methods with complete runs to compare)\n"]
            against = baseline_tests(runs.runs, family, value, ["task_tag", *context]) if shown != family else None
            if against is not None and not against.empty:
                csvs[f"baseline_tests_{name}_{value}.csv"] = against
                lines += ["\nEach method against the baselines (Bonferroni over these comparisons):\n\n",
                          table(against)]
    return lines, csvs


def _idle_section(runs: Runs, context: list[str]) -> tuple[list[str], dict]:
    """Sect. 4.7: the same methods with idle exclusion on and off, when both are present."""
    done = runs.complete
    if "idle_exclusion" not in done or done["idle_exclusion"].nunique() < 2:
        return [], {}
    lines = ["## Idle exclusion (Sect. 4.7)\n\n",
             "Per task and method, the fittest teams of runs with idle exclusion off (a) and on (b); `change` is "
             "(on - off) / off. One comparison per data set, so the threshold is 0.05. The paper found the "
             "fittest teams 46 % (CCGA), 53 % (MESP) and 60 % (CONE) lower with idle exclusion.\n"]  # fmt: skip
    others = [c for c in context if c != "idle_exclusion"]
    csvs = {}
    for value in stats.VALUES:
        if value not in runs.runs:
            continue
        methods = list(dict.fromkeys(done["method"]))
        _, pairs = _tests(runs.runs, methods, others, value, group="idle_exclusion",
                          within=["task_tag", "method", *others])  # fmt: skip
        if pairs.empty:
            continue
        flip = pairs["a"].astype(bool)  # order as off (a), on (b)
        for x, y in (("a", "b"), ("n_a", "n_b"), ("mean_a", "mean_b")):
            pairs.loc[flip, [x, y]] = pairs.loc[flip, [y, x]].to_numpy()
        pairs.loc[flip, ["t", "cohens_d"]] = -pairs.loc[flip, ["t", "cohens_d"]]
        pairs.insert(pairs.columns.get_loc("mean_b") + 1, "change",
                     (pairs["mean_b"] - pairs["mean_a"]) / pairs["mean_a"].where(pairs["mean_a"] != 0))  # fmt: skip
        csvs[f"idle_{value}.csv"] = pairs
        lines += [f"\n### {VALUE_NAMES.get(value, value)}\n\n", table(pairs)]
    return lines, csvs


def _regulation_section(runs: Runs) -> tuple[list[str], dict]:
    """Sect. 3.2's regulation as it ran: how often CONE's GDM and SDM let populations recombine."""
    frame = regulation_table(runs)
    if frame.empty:
        return [], {}
    return ["## CONE's regulation (Sect. 3.2)\n\n",
            "Per run of the CONE family (metrics.csv): GST and SST at the first and last generation; generations in "
            "which the SDM let at least one population pair through (`generations_with_pairs`) and in which two "
            "populations recombined (the GDM found sub-populations closer than GST); recombinations in all; the "
            "smallest genotype distance between candidate sub-populations (`gdm_min`: over the run, and the median "
            "of the per-generation minimum); the best team's held-out capture fitness.\n\n",
            table(frame)], {"regulation.csv": frame}  # fmt: skip


def _behaviour_section(runs: Runs) -> tuple[list[str], dict]:
    """Roles of the fittest teams and the Sect. 4.8 lesion, replayed on each complete run's held-out lifetimes."""
    from cone_mj.analysis.behaviour_tables import lesion_by_method, roles_by_method

    paths, without_team = screen.behaviour_paths(runs)
    if not paths:
        return [], {}
    per_predator, roles = roles_by_method(paths)
    per_run, lesion = lesion_by_method(paths)
    lines = ["## Roles of the fittest teams (Sects. 4.1-4.3)\n\n",
             "Each complete run's best team replayed on its 10 held-out lifetimes; the fraction of the capture "
             "iterations (captured, the 20 before a capture, or two predators within 0.12 m of the prey) each "
             "predator spent in each role (docs/behaviour.md), averaged per method; `n_<role>`: predators whose "
             "most frequent role it is.\n\n", table(roles),
             "\n## Behavioural lesion (Sect. 4.8, Table 4)\n\n",
             "The same teams with every predator's flanker and knocker behaviour replaced by the heuristic "
             "controller while it is detected; capture fitness lesioned as a percentage of unlesioned (NaN when "
             "the unlesioned team never captures); `switched`: the share of predator-iterations the heuristic "
             "drove.\n\n", table(lesion)]  # fmt: skip
    if without_team:
        lines += ["\nLeft out of the role and lesion tables (no best_team.npz to replay): "
                  + ", ".join(f"`{Path(p).name}`" for p in without_team) + "\n"]
    return lines, {"roles.csv": per_predator, "roles_by_method.csv": roles, "lesion.csv": per_run,
                   "lesion_by_method.csv": lesion}


def _figures(runs: Runs, figdir: Path, context: list[str], scored: Runs | None = None) -> list[str]:
    """Every figure of the report; markdown lines embedding them (`scored`: the runs with the baselines' rows)."""
    lines = ["## Figures\n"]
    done = (scored or runs).complete.copy()
    gens, pops = runs.generations.copy(), runs.populations.copy()
    for frame in (gens, pops, done):
        frame["series"] = _series(frame, context)
    order = [m for m in FIG14 + FIG15 if m in set(runs.runs["method"])]
    order += [m for m in dict.fromkeys(runs.runs["method"]) if m not in order]
    order += [b for b in BASELINES if b not in order]
    series = sorted(set(gens["series"]) | set(done["series"]),
                    key=lambda s: (order.index(s.split(" [")[0]), s))  # fmt: skip
    jobs = []
    for task in dict.fromkeys(runs.runs["task_tag"]):
        g, p = gens[gens["task_tag"] == task], pops[pops["task_tag"] == task]
        if not g.empty:
            jobs.append((f"learning curves, {task}", f"curves_{task}.png",
                         lambda path, g=g, task=task: figures.learning_curves(g, path, series, task, by="series")))
        if not p.empty:
            jobs.append((f"S and behaviour labels of the populations' fittest controllers, {task}",
                         f"composition_{task}.png",
                         lambda path, p=p, task=task: figures.composition(p, path, series, task, by="series")))  # fmt: skip
    methods = list(dict.fromkeys(done["method"]))
    present = [b for b in BASELINES if b in methods]
    for name, family in families([m for m in methods if m not in BASELINES]):
        shown = family + (present if name == "fig14" else [])
        data = done[done["method"].isin(shown)]
        if "test_capture_fitness" not in data or data["test_capture_fitness"].isna().all():
            continue
        fam_series = [s for s in series if s.split(" [")[0] in shown]
        table_ = _tests(data, shown, [], "test_capture_fitness", group="series", within=["task_tag"])[0]
        pairs = _tests(data[data["method"].isin(family)], family, [], "test_capture_fitness", group="series",
                       within=["task_tag"])[1]  # fmt: skip
        paper = "Fig. 14" if name == "fig14" else "Fig. 15"
        title = (f"{paper}-style: held-out capture fitness of each run's fittest team\n"
                 "mean and sd over runs; * = significantly above every other (t-test, Bonferroni)")  # fmt: skip
        jobs.append((f"{paper}-style bars ({', '.join(family)})", f"{name}.png",
                     lambda path, t=table_, pr=pairs, s=fam_series, title=title:
                     figures.bars(t, pr, s, path, "iterations immobilized per epoch", title, by="series",
                                  baselines=BASELINES)))  # fmt: skip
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


def _with_baselines(runs: Runs, context: list[str], out: Path) -> Runs:
    """The runs frame with the heuristic and random teams' rows (baselines.csv), for the tables and Fig. 14."""
    rows = baseline_rows(runs.runs, context, plan_from)
    rows.to_csv(out / "baselines.csv", index=False)
    if rows.empty:
        return runs
    frame = pd.concat([runs.runs, rows], ignore_index=True)
    frame["complete"] = frame["complete"].astype(bool)
    return dataclasses.replace(runs, runs=frame)


def build(runs: Runs, out: Path, source: str, behaviour: bool = True, baselines: bool = True,
          left: list[tuple[str, str]] | None = None) -> None:  # fmt: skip
    """Write report.md, the tidy CSVs (parquet too when pyarrow is installed) and figures/ into `out`; `left`:
    runs already left out (path, why), to which runs missing a file and repeated runs are added."""
    figdir = out / "figures"
    figdir.mkdir(parents=True)
    left = list(left or [])
    left += screen.missing_files(runs)
    runs = screen.without(runs, [p for p, _ in left])
    context = context_keys(runs)
    repeated = screen.duplicates(runs, context)
    runs, left = screen.without(runs, [p for p, _ in repeated]), left + repeated
    for path, why in left:
        print(f"{PROG}: warning: left out {path}: {why}", file=sys.stderr)
    for name in FRAMES:
        getattr(runs, name).to_csv(out / f"{name}.csv", index=False)
    _parquet(runs, out)
    scored = _with_baselines(runs, context, out) if baselines else runs
    stats_lines, stats_csvs = _stats_section(scored, context)
    idle_lines, idle_csvs = _idle_section(runs, context)
    regulation_lines, regulation_csvs = _regulation_section(runs)
    behaviour_lines, behaviour_csvs = _behaviour_section(runs) if behaviour else ([], {})
    for filename, frame in {**stats_csvs, **idle_csvs, **regulation_csvs, **behaviour_csvs}.items():
        frame.to_csv(out / filename, index=False)
    done, total = int(runs.runs["complete"].sum()), len(runs.runs)
    head = [f"# cone_mj report: {source}\n\n",
            f"Made {_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%d %H:%M UTC')} by `{PROG}`. {total} runs, {done} "
            f"complete. Methods: {', '.join(dict.fromkeys(runs.runs['method']))}. Tasks: "
            f"{', '.join(map(str, dict.fromkeys(runs.runs['task_tag'])))}. Protocols: "
            f"{', '.join(map(str, dict.fromkeys(runs.runs['protocol'])))}. Swept: {', '.join(runs.swept) or 'nothing'}"
            f"{'; data sets split by ' + ', '.join(context) if context else ''}.\n\n"
            "Tidy data: `runs.csv`, `generations.csv`, `populations.csv` (columns: docs/experiments.md); "
            "every table below is also a CSV here.\n\n"]  # fmt: skip
    body = head + screen.left_out_lines(left) + drift_lines(runs.runs) + _runs_section(scored) + ["\n"] + stats_lines + ["\n"] + idle_lines + ["\n"]
    body += regulation_lines + ["\n"]
    body += behaviour_lines + ["\n"]
    body += _figures(runs, figdir, context, scored)
    (out / "report.md").write_text("".join(body))
    drift = drift_summary(runs.runs)
    if drift:
        print(f"{PROG}: warning: {drift} (listed at the top of report.md)", file=sys.stderr)


# -- the command ----------------------------------------------------------------------------------------
class ReportError(ValueError):
    """Bad input to the report command (one line)."""


def _target(out: Path) -> Path:
    """Check that `out` may be written (its parent is a directory; it is not a file or a foreign directory)."""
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


def write_report(source: str | Path, out: str | Path | None = None, behaviour: bool = True,
                 baselines: bool = True) -> Path:  # fmt: skip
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
    parser = argparse.ArgumentParser(prog=PROG, description="Turn cone_mj runs (a sweep directory, a run "
                                     "directory or a glob) into report.md, figures and tidy CSVs.")  # fmt: skip
    parser.add_argument("source", metavar="SWEEP_DIR", help="a directory of runs (searched recursively) or a glob")
    parser.add_argument("--out", default=None, help="where to write the report (default SWEEP_DIR/report; ./report for a glob)")
    parser.add_argument("--no-baselines", action="store_true",
                        help="skip the heuristic and random teams (they are evaluated on every run's held-out lifetimes)")
    parser.add_argument("--no-behaviour", action="store_true",
                        help="skip the role and lesion tables (they replay every complete run's best team)")
    args = parser.parse_args(argv)
    try:
        out = write_report(args.source, args.out, behaviour=not args.no_behaviour, baselines=not args.no_baselines)
    except (LoadError, ReportError) as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    print(f"{PROG}: wrote {out / 'report.md'}")
    return 0
