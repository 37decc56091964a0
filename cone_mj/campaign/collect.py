"""Campaigns in the repository (SPEC §11): finished runs' small files in docs/results/<campaign>/runs/.

`cone-mj-collect RUN_OR_SWEEP... --into docs/results/<campaign>/runs/<experiment>` copies what a report needs
of every complete run (config, overrides, versions, metrics, summary, best team; never checkpoints or videos)
into one folder per run, named `<method>_<task>_seed<N>`, so a campaign that moves between machines keeps its
results and `cone-mj-report` regenerates from the repository alone. Collecting again is a no-op.
"""

from __future__ import annotations

import argparse
import filecmp
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

from cone_mj import rundir
from cone_mj.analysis.discovery import LoadError, find_runs
from cone_mj.core import messages
from cone_mj.core.progress import spoken
from cone_mj.resolve.task import task_tag
from cone_mj.rundir.files import OVERRIDES

PROG = "cone-mj-collect"
# what a committed run holds; each is small (best_team.npz: a few KB)
NEEDED = (rundir.CONFIG, rundir.METRICS, rundir.SUMMARY, rundir.BEST_TEAM, rundir.VERSIONS)
KEPT = (*NEEDED, OVERRIDES)  # a method run's; a policy run keeps its policy file instead (needed())


def name_of(config: dict) -> str:
    """`<method>_<task tag>_seed<N>`: a committed run's folder (unique within a campaign's experiment)."""
    return f"{config['method']['name']}_{task_tag(config['task'])}_seed{config['seed']}"


def run_name(run_dir: Path) -> str:
    """The committed folder name of a run directory, from its config."""
    from cone_mj.analysis.run_frames import run_config

    return name_of(run_config(run_dir))


def needed(run_dir: Path) -> tuple[str, ...]:
    """What a committed run of run_dir holds; a policy run (summary.json's `policy`, IPPO's) has its policy
    file in place of a best team."""
    try:
        policy = json.loads((Path(run_dir) / rundir.SUMMARY).read_text()).get("policy")
    except (OSError, ValueError, AttributeError):
        policy = None
    if not isinstance(policy, str) or Path(policy).name != policy or policy in ("", ".", ".."):
        return NEEDED
    return (*(f for f in NEEDED if f != rundir.BEST_TEAM), policy)


def missing(run_dir: Path) -> list[str]:
    """The committed-run files a run directory lacks."""
    return [f for f in needed(run_dir) if not (Path(run_dir) / f).is_file()]


def _same(a: Path, b: Path) -> bool:
    return all(
        (a / f).is_file() == (b / f).is_file()
        and (not (a / f).is_file() or filecmp.cmp(a / f, b / f, shallow=False))
        for f in (*needed(a), OVERRIDES)
    )


def collect(sources: list[str | Path], into: str | Path) -> tuple[list[Path], list[str]]:
    """Copy every complete run under `sources` into `into/<name>/`; (written, skipped reasons). A run already
    collected with the same files is skipped; a different run under the same name is refused (ValueError)."""
    into = Path(into)
    dirs = [d for s in sources for d in find_runs(s)]
    written, skipped = [], []
    plan = []
    for d in dirs:
        lack = missing(d)
        if lack:
            skipped.append(f"{d}: not finished or incomplete (no {', '.join(lack)}); collect it when it ends")
            continue
        name = run_name(d)
        target = into / name
        if any(n == name for _, n in plan):
            raise ValueError(
                f"{d} and another source run are both {name}: collect them into different experiments"
            )
        if target.exists():
            if _same(d, target):
                skipped.append(f"{d}: already collected as {target}")
                continue
            raise ValueError(
                f"{target} already holds another run than {d}: collect into another experiment folder"
            )
        plan.append((d, name))
    into.mkdir(parents=True, exist_ok=True)
    for d, name in plan:
        try:
            with rundir.lock(d):  # a run still drawing its figures rewrites summary.json: wait for it to end
                _copy(d, into, name)
        except rundir.Busy:
            skipped.append(
                f"{d}: still running (its process holds the run directory); collect it when it ends"
            )
            continue
        written.append(into / name)
    return written, skipped


def _copy(run_dir: Path, into: Path, name: str) -> None:
    """The run's files to keep (needed() and its overrides) into into/name, whole or not at all (written
    aside, then renamed)."""
    tmp = Path(tempfile.mkdtemp(prefix=f".{name}.", dir=into))
    os.chmod(tmp, 0o755)  # mkdtemp's 0700 would keep a committed run from others on a shared machine
    try:
        for f in (*needed(run_dir), OVERRIDES):
            if (run_dir / f).is_file():
                (tmp / f).parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(run_dir / f, tmp / f)
        os.replace(tmp, into / name)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def collected_line(campaign: str, experiment: str, run: Path) -> str:
    """'<campaign> campaign <experiment>: <run> collected (held-out capture 39.6 +- 39.86, 6 of 10 lifetimes;
    wall 1 h 26 min)', from the run's summary.json (what it lacks is left out): its commit message."""
    try:
        summary = json.loads((run / rundir.SUMMARY).read_text())
    except (OSError, ValueError):
        summary = {}
    figures = []
    test = summary.get("test") if isinstance(summary, dict) else None
    try:
        figures.append(
            f"held-out capture {test['capture_fitness']:.4g} +- {test['capture_fitness_sd']:.4g}, "
            f"{test['lifetimes_with_capture']} of {test['lifetimes']} lifetimes"
        )
    except (TypeError, KeyError, ValueError):
        pass
    wall = summary.get("wall_seconds") if isinstance(summary, dict) else None
    if isinstance(wall, int | float):
        figures.append(f"wall {spoken(wall)}")
    said = f" ({'; '.join(figures)})" if figures else ""
    return f"{campaign} campaign {experiment}: {run.name} collected{said}"


def main(argv: list[str] | None = None) -> int:
    """The command line: exit 0 listing what it wrote, 2 with one line on bad input."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Copy finished runs' small files (no checkpoints) "
        "into a campaign folder that is committed with the repository.",
    )
    parser.add_argument(
        "sources", nargs="*", metavar="RUN_OR_SWEEP", help="run or sweep directories (or globs)"
    )
    parser.add_argument(
        "--into", required=True, help="the experiment folder, e.g. docs/results/regime/runs/h2"
    )
    parser.add_argument(
        "--from-tidy",
        metavar="REPORT_DIR",
        help="rebuild the runs of a report's tidy CSVs "
        "(runs.csv, generations.csv, populations.csv) whose run directories are gone",
    )
    args = parser.parse_args(argv)
    if bool(args.sources) == bool(args.from_tidy):
        messages.error("give either run or sweep directories or --from-tidy REPORT_DIR", PROG)
        return 2
    try:
        if args.from_tidy:
            from cone_mj.campaign.tidy import from_tidy

            written, skipped = from_tidy(args.from_tidy, args.into), []
        else:
            written, skipped = collect(args.sources, args.into)
    except (LoadError, ValueError, OSError, KeyError) as e:
        messages.error(str(e), PROG)
        return 2
    for line in skipped:
        print(f"{PROG}: skipped {line}", file=sys.stderr)
    for w in written:
        print(f"{PROG}: wrote {w}")
    print(f"{PROG}: {len(written)} collected, {len(skipped)} skipped, into {args.into}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
