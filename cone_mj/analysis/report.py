"""`cone-mj-report SWEEP_DIR [--out DIR]`: runs -> report.md (tables, Sect. 4.5 tests, figures), tidy CSVs.

The report is built in a temporary directory next to `--out` and renamed into place, so a failure leaves
nothing half-written; bad input ends with one line `cone-mj-report: error: ...` and exit code 2.
"""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
from pathlib import Path

from cone_mj.analysis.discovery import LoadError, find_runs
from cone_mj.analysis.report_build import PROG, build
from cone_mj.analysis.results import load_runs
from cone_mj.core import messages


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
    """Run `cone-mj-report SWEEP_DIR [--out DIR] [--no-baselines] [--no-behaviour]`: write a sweep's report.

    It writes report.md, its figures and tidy CSVs of the runs in SWEEP_DIR (searched recursively, or a
    glob) into --out (default SWEEP_DIR/report, ./report for a glob); --no-baselines skips the heuristic and
    random teams, --no-behaviour the role and lesion tables.

    Args:
        argv: the arguments; None: the command line's.

    Returns:
        The exit code: 0 once the report's path is printed, 2 after one line on bad input.
    """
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
