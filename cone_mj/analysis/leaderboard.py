"""`python -m cone_mj.analysis.leaderboard RUNS... --out DIR`: committed runs -> a leaderboard per task
(README.md, leaderboard.csv, leaderboard.json), the same bytes every time from the same runs on one host.

Each file is written whole or not at all (built first, then renamed into place), and the folder's other files
(the campaign file, its runs) stay; bad input ends with one line `python -m cone_mj.analysis.leaderboard:
error: ...` and exit code 2.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path

import pandas as pd

from cone_mj.analysis import leaderboard_tables as tables
from cone_mj.analysis.discovery import LoadError, find_runs
from cone_mj.analysis.leaderboard_tables import BENCHMARK, PLANNED, LeaderboardError
from cone_mj.analysis.results import Runs, load_runs
from cone_mj.core import messages
from cone_mj.rundir.files import atomic_write

PROG = "python -m cone_mj.analysis.leaderboard"
FILES = ("README.md", "leaderboard.csv", "leaderboard.json")
COLUMNS = (
    "task",
    "rank",
    "entry",
    "method",
    "settings",
    "status",
    "n",
    "seeds",
    "iqm",
    "iqm_low",
    "iqm_high",
    "mean",
    "sd",
    "lifetimes_with_capture",
    "lifetimes",
    "compute",
    "compute_unit",
    "reference_method",
    "core_hours",
    "core_hours_total",
    "cores_recorded",
)
HEADER = (
    "| method | held-out capture IQM [95 % CI] | mean ± sd | lifetimes with a capture | compute per run "
    "| core-hours per run | seeds |\n|---|---|---|---|---|---|---|\n"
)

NOTES = """\
One table per task (`PROTOCOL-TASKTAG`), one row per method and setting, best first (by the IQM, then the
mean). What each column is:

- **held-out capture IQM [95 % CI]**: each run's best team on its 10 held-out lifetimes (summary.json
  `test.capture_fitness`: iterations with the prey immobilized per epoch, the paper's fitness); the
  interquartile mean over the seeds with its 95 % percentile bootstrap interval (10,000 resamples from a
  fixed seed: `cone_mj.analysis.inference.iqm_interval`, the report's), none for one seed.
- **mean ± sd**: over the seeds (sd with ddof 1, as the report).
- **lifetimes with a capture**: held-out lifetimes in which the team immobilized the prey, summed over the
  seeds (10 per seed).
- **compute per run**: a run's training budget: team evaluations (summary.json `evaluations`, without the
  250 validation evaluations with which a built-in method picks its best team, as `cone_mj.Problem`'s
  budget), or an outside run's `outside.budget` in its `outside.budget_unit` (e.g. environment steps);
  mean over the seeds.
- **core-hours per run**: the run's wall time (summary.json `wall_seconds`, else metrics.csv `seconds`
  summed) times its `workers`, mean over the seeds; "≥" where a run left `workers` unset (one process per
  core of a host that is not recorded), counted as one core. Hosts differ by up to about 5x a core
  (docs/results/regime/README.md), so these compare costs roughly; the team evaluations are exact.
- **seeds**: the run seeds; a seed fixes the run and its held-out lifetimes.

A setting in brackets (`mesp (credit=focal)`, `cone (generations=150)`) is a method parameter or protocol
value that differs from its preset (conf/method/NAME.yaml, conf/protocol/NAME.yaml): its runs are a row of
their own, never pooled with the method's. `credit=focal` is the paper's literal reading of a genotype's
credit, which MESP's and CONE's runs written before `participations` became their default used
(docs/algorithms.md, "Credit"). The **heuristic team** (every predator the hand-written chaser)
and **random teams** (genotypes drawn from the initial gene range) are `cone_mj.analysis.baselines`, as in
`cone-mj-report`: scored on each seed's held-out lifetimes while this was generated, here on {cpu} (numpy
{simd}); the heuristic team's search scores move on an AVX-512 host unless numpy is held to X86_V3
(docs/results/regime/README.md, "Baselines and the host"). "not run yet": a method issue 39 puts on this
board (CMA-ES `cmaes`, IPPO `ippo`) with no committed run of the task; the row fills in once one is
committed and the command is run again.

"""


def _load(sources: list[str]) -> tuple[Runs, list[tuple[str, str]]]:
    """Every run under the sources (each path once, in the order given); unreadable ones left out."""
    for s in sources:
        find_runs(s)  # a source with no runs is the first thing to tell
    left: list[tuple[str, str]] = []
    parts = [load_runs(s, on_error=lambda d, why: left.append((str(d), why))) for s in sources]
    frames = {
        name: pd.concat([getattr(p, name) for p in parts], ignore_index=True).drop_duplicates(
            "path" if name == "runs" else None
        )
        for name in ("runs", "generations")
    }
    runs = Runs(frames["runs"].reset_index(drop=True), frames["generations"], frames["generations"].iloc[0:0])
    return runs, left


def _boards(frame: pd.DataFrame, asked: list[str] | None) -> list[str]:
    """The tasks to tabulate: those asked (each must have runs), else the benchmark's tasks present."""
    present = list(dict.fromkeys(frame["board"]))
    if asked:
        for task in asked:
            if task not in present:
                raise LeaderboardError(
                    f"--tasks {task} is not allowed: choose from {', '.join(present)} "
                    "(the tasks of the runs given)"
                )
        return list(dict.fromkeys(asked))
    chosen = [t for t in BENCHMARK if t in present]
    if not chosen:
        raise LeaderboardError(
            f"the runs given hold none of the leaderboard's tasks ({', '.join(BENCHMARK)}): "
            f"name theirs with --tasks ({', '.join(present)})"
        )
    return chosen


def build(sources: list[str], asked: list[str] | None = None, planned: dict = PLANNED) -> dict:
    """The leaderboard of the runs under `sources`: its tasks (caption and rows) and the runs left out."""
    runs, left = _load(sources)
    frame, repeats = tables.scored_runs(runs)
    if frame.empty:
        raise LeaderboardError(f"{', '.join(sources)}: no complete run with a held-out test in it")
    boards = []
    for board in _boards(frame, asked):
        full = pd.concat([frame, tables.baselines_of(frame, board)], ignore_index=True)
        rows = [{c: r.get(c) for c in COLUMNS} for r in tables.rows_of(full, board, planned)]
        boards.append({**tables.caption(frame, board), "rows": rows})
    return {"tasks": boards, "left_out": _left_out(left, repeats)}


def _left_out(left: list[tuple[str, str]], repeats: list[tuple[str, str]]) -> list[dict]:
    """The runs left out: each unreadable one, and the repeats as one entry per folder and earlier folder."""
    here = Path.cwd().resolve()
    out = [{"runs": _relative(p, here), "count": 1, "why": why} for p, why in left]
    plural = {True: "runs", False: "run"}
    folders: dict[tuple[str, str], int] = {}
    for path, first in repeats:
        key = (_relative(str(Path(path).parent), here), _relative(str(Path(first).parent), here))
        folders[key] = folders.get(key, 0) + 1
    out += [
        {
            "runs": f,
            "count": n,
            "why": f"{n} {plural[n > 1]} of the same method, setting, task and seed as in {g}",
        }
        for (f, g), n in folders.items()
    ]
    for entry in out:
        messages.warning(f"left out {entry['runs']}: {entry['why']}", PROG)
    return out


def _wrapped(command: str, width: int = 100) -> str:
    """The command as a shell reads it, over lines of at most `width` characters where it is longer (`\\`
    continuations, `--out DIR` kept together); a word longer than a line stands alone."""
    if len(command) <= width:
        return command
    words = [shlex.quote(w) for w in shlex.split(command)]
    units = []  # a flag and its value go on one line
    for w in words:
        if units and units[-1].startswith("--") and " " not in units[-1]:
            units[-1] += f" {w}"
        else:
            units.append(w)
    lines = [units[0]]
    for u in units[1:]:
        if len(lines[-1]) + len(u) + 3 > width:  # " " + u + " \\"
            lines.append(f"    {u}")
        else:
            lines[-1] += f" {u}"
    return " \\\n".join(lines)


def _relative(path: str, here: Path) -> str:
    """A path under the working directory relative to it (as the report's CSVs name runs), else as found."""
    try:
        return str(Path(path).resolve().relative_to(here))
    except ValueError:
        return path


def _f(v) -> str:
    return "n/a" if v is None else f"{v:.2f}"


def _cells(row: dict) -> str:
    """A row of the markdown table."""
    if row["status"] == "not run yet":
        return f"| {row['entry']} | not run yet | | | | | |\n"
    iqm = f"{_f(row['iqm'])} [{_f(row['iqm_low'])}, {_f(row['iqm_high'])}]"
    if row["iqm_low"] is None:
        iqm = f"{_f(row['iqm'])} (one seed)"
    compute, hours = "none (not trained)", ""
    if row["status"] != "baseline":
        compute = f"{row['compute']:,.0f} {row['compute_unit']}" if row["compute"] is not None else "n/a"
        hours = ("" if row["cores_recorded"] else "≥ ") + _f(row["core_hours"])
    entry = f"**{row['entry']}**" if row["status"] == "baseline" else row["entry"]
    return (
        f"| {entry} | {iqm} | {_f(row['mean'])} ± {_f(row['sd'])} | {row['lifetimes_with_capture']} of "
        f"{row['lifetimes']} | {compute} | {hours} | {row['seeds']} |\n"
    )


def _title(board: dict) -> str:
    selector = ", ".join(f"{k.replace('_', ' ')} {board[k]}" for k in ("team_type", "task_id") if k in board)
    shared = f"; every run at {board['settings']}" if board["settings"] else ""
    return f"## {board['task']}: protocol {board['protocol']}, {board['family']} {selector}{shared}\n\n"


def readme(board: dict, command: str) -> str:
    """README.md: the command, what each column is, one table per task, and the runs left out."""
    from cone_mj.core.versions import cpu_model, numpy_simd

    text = [
        "# Leaderboard\n\nRegenerate it from the repository's root with\n\n",
        f"```bash\n{_wrapped(command)}\n```\n\n",
        NOTES.format(cpu=cpu_model() or "an unrecorded CPU", simd=numpy_simd() or "baseline"),
    ]
    for b in board["tasks"]:
        text += [_title(b), HEADER, *[_cells(r) for r in b["rows"]], "\n"]
    if board["left_out"]:
        text.append("Left out of every table (of runs that repeat each other, the first found is kept):\n\n")
        text += [f"- `{e['runs']}`: {e['why']}\n" for e in board["left_out"]]
    return "".join(text)


def write(sources: list[str], out: str | Path, asked: list[str] | None = None, command: str = "") -> Path:
    """Build the leaderboard of `sources` and write README.md, leaderboard.csv and .json into `out`."""
    out = Path(out).absolute()
    if out.exists() and (not out.is_dir() or (any(out.iterdir()) and not (out / FILES[1]).is_file())):
        raise LeaderboardError(f"--out {out}: it exists and is not a leaderboard's directory")
    if not out.parent.is_dir():
        raise LeaderboardError(f"--out {out}: its parent directory {out.parent} does not exist")
    board = build(sources, asked)
    frame = pd.DataFrame([r for b in board["tasks"] for r in b["rows"]], columns=list(COLUMNS))
    ints = ["rank", "n", "lifetimes_with_capture", "lifetimes"]
    frame[ints] = frame[ints].astype("Int64")  # a "not run yet" row leaves them empty, not 1.0s
    texts = (
        readme(board, command),
        frame.to_csv(index=False),
        json.dumps({"command": command, **board}, indent=1) + "\n",
    )
    out.mkdir(exist_ok=True)
    for name, text in zip(
        FILES, texts, strict=True
    ):  # each whole or not at all; the folder's other files stay
        atomic_write(out / name, text.encode())
    return out


def main(argv: list[str] | None = None) -> int:
    """The command line; exit 0 with the README's path, 2 with one line on bad input."""
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", metavar="RUNS", help="directories of runs (searched recursively)")
    parser.add_argument("--out", required=True, help="the leaderboard's directory (replaced when it is one)")
    parser.add_argument(
        "--tasks",
        default=None,
        help=f"comma-separated tasks, PROTOCOL-TASKTAG (default: those of {', '.join(BENCHMARK)} present)",
    )
    args = parser.parse_args(argv)
    asked = [t.strip() for t in args.tasks.split(",") if t.strip()] if args.tasks else None
    given = [*args.runs, *(["--tasks", args.tasks] if args.tasks else []), "--out", args.out]
    command = f"{PROG} {shlex.join(given)}"
    try:
        out = write(args.runs, args.out, asked, command)
    except (LoadError, LeaderboardError) as e:
        messages.error(str(e), PROG)
        return 2
    print(f"{PROG}: wrote {out / FILES[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
