"""`make run` / `python -m cone_mj.campaign.first_run`: the benchmark's question in miniature.

CONE and CNE evolve team type 2 at protocol `quick` (seed 0), one job after the other in one sweep directory;
then `cone-mj-report` compares them with the heuristic and random teams on the same held-out lifetimes, the
terminal gets the runs and statistics in a few lines, and the fittest team is filmed on a held-out lifetime in
which it captures (capture.mp4, capture.png). The single-run commands (`cone-mj ...`) are unchanged.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from cone_mj import rundir
from cone_mj.core import checks, messages

METHODS = ("cone", "cne")
PROTOCOL = "quick"
PROG = "cone-mj-first-run"


def _jobs(
    methods, seed: int, extra: list[str], sweep: Path, protocol: str = PROTOCOL
) -> list[tuple[str, list[str]]]:
    return [
        (
            m,
            [
                f"method={m}",
                f"protocol={protocol}",
                f"seed={seed}",
                "render=false",
                *extra,
                f"hydra.run.dir={sweep / f'{i}_{m}_team2_seed{seed}'}",
            ],
        )
        for i, m in enumerate(methods)
    ]


def _evolve(jobs, out, protocol: str = PROTOCOL) -> float:
    """Run each job with the cone-mj CLI (its own progress bar shows the generation and ETA); wall seconds."""
    import subprocess  # each job is a cone-mj process: the CLI reads its own process's command line

    started = time.perf_counter()
    for i, (method, args) in enumerate(jobs):
        print(
            f"{PROG}: job {i + 1} of {len(jobs)}: {method} on team type 2, protocol {protocol}",
            file=out,
            flush=True,
        )
        code = subprocess.call([sys.executable, "-m", "cone_mj", *args])
        if code != 0:
            raise SystemExit(code)
    return time.perf_counter() - started


def summary_lines(report_dir: Path) -> list[str]:
    """The terminal's few lines: per method and baseline, held-out capture fitness and captures, from
    runs.csv."""
    import pandas as pd

    runs = pd.read_csv(report_dir / "runs.csv")
    base = (
        pd.read_csv(report_dir / "baselines.csv")
        if (report_dir / "baselines.csv").is_file()
        else runs.iloc[0:0]
    )
    lines = [
        "held-out capture fitness (iterations immobilized per epoch, the paper's fitness; 10 lifetimes each):"
    ]
    for frame in (runs, base):
        for r in frame.itertuples():
            lines.append(
                f"  {r.method:<10} {r.test_capture_fitness:7.2f} +- {r.test_capture_fitness_sd:6.2f}   "
                f"captures in {int(r.test_lifetimes_with_capture)}/{int(r.test_lifetimes)} lifetimes"
            )
    return lines


def film_fittest(sweep: Path, report_dir: Path) -> tuple[str, dict] | None:
    """capture.mp4 and capture.png (rundir.VIDEO, STILL) in the sweep directory: the fittest method's best
    team on the first held-out lifetime in which it captures (None when no run has a best team)."""
    import pandas as pd

    from cone_mj.analysis.video import load_best_team, render_capture
    from cone_mj.core.seeds import heldout_seeds
    from cone_mj.experiment.run_figures import RENDER_FRAMES, RENDER_SIZE

    runs = pd.read_csv(report_dir / "runs.csv").sort_values(
        "test_capture_fitness", ascending=False, kind="stable"
    )
    if runs.empty:
        return None
    best = runs.iloc[0]
    run_dir = Path(best["path"])
    summary = json.loads((run_dir / rundir.SUMMARY).read_text())
    per = summary["test"]["capture_per_lifetime"]
    lifetime = next((i for i, c in enumerate(per) if c > 0), 0)
    setup = load_best_team(run_dir).setup
    epochs = min(setup.factory.n_epochs, max(1, RENDER_FRAMES // setup.task.iterations))
    seed = int(heldout_seeds(int(best["seed"]))[lifetime])
    _, _, video = render_capture(
        run_dir, sweep / rundir.VIDEO, epochs=epochs, seed=seed, png=sweep / rundir.STILL, size=RENDER_SIZE
    )
    return str(best["method"]), {**video, "lifetime": lifetime}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="the runs' seed (default 0)")
    parser.add_argument("--out", default=None, help="the sweep directory (default runs/first/<time>)")
    parser.add_argument("--protocol", default=PROTOCOL, help=f"the runs' protocol (default {PROTOCOL})")
    parser.add_argument("overrides", nargs="*", help="more cone-mj overrides for both runs, e.g. workers=1")
    args = parser.parse_args(argv)
    if not checks.is_run_seed(args.seed):
        messages.error(f"--seed {args.seed} is not allowed: a seed is >= 0", PROG)
        return 2
    from cone_mj.analysis.report import write_report

    sweep = Path(args.out) if args.out else rundir.reserve(Path("runs") / "first" / rundir.stamp())
    started = time.perf_counter()
    evolved = _evolve(
        _jobs(METHODS, args.seed, args.overrides, sweep, args.protocol), sys.stdout, args.protocol
    )
    report = write_report(sweep, sweep / "report", behaviour=False)
    print("\n".join(summary_lines(report)))
    try:
        filmed = film_fittest(sweep, report)
    except Exception as e:  # no GL, no ffmpeg: the comparison stands without its video
        from cone_mj.experiment.run_figures import warn

        warn("capture video not rendered", e)
        filmed = None
    if filmed:
        method, video = filmed
        fc = video["first_capture"]
        moment = (
            f"first capture at epoch {fc['epoch'] + 1}, iteration {fc['iteration'] + 1}"
            if fc
            else "no capture in it: no held-out lifetime of any run captures"
        )
        print(
            f"{rundir.VIDEO}, {rundir.STILL}: {method}'s best team on held-out lifetime "
            f"{video['lifetime'] + 1} ({moment})"
        )
    curves = report / "figures" / "curves_team2.png"
    print(f"report: {report / 'report.md'} (learning curves of both methods: {curves})")
    print(
        f"evolution {evolved:.0f} s, all {time.perf_counter() - started:.0f} s; at this scale CNE usually "
        "wins: the paper's claim needs the paper's regime (docs/results/regime/)"
    )
    print(f"sweep directory: {sweep}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
