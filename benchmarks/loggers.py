"""What logging costs a generation (issue 41; target: at most 2 % of a lab generation for TensorBoard and
MLflow).

    python benchmarks/loggers.py [--from RUN_DIR] [--generations 50] [--loggers csv tensorboard mlflow]

Replays a committed lab run's metrics.csv rows (default docs/results/regime/runs/lab-team2/cone_team2_seed2,
its config.yaml as the parameters) into each logger as the runner does after a generation, in a temporary
run directory (MLflow: its default sqlite store runs/mlflow/ there), and times each logger's own work per
generation; `csv` is the runner's own row (format_row + the fsynced append of metrics.csv). Medians, and
their share of the lab generation's wall time (the median of that run's `seconds` column). Writes
benchmarks/results/loggers.json (--out) and prints a table.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "docs/results/regime/runs/lab-team2/cone_team2_seed2"
OUT = Path(__file__).parent / "results" / "loggers.json"
LOGGERS = ("csv", "tensorboard", "mlflow")


class Parser(argparse.ArgumentParser):
    """argparse with every error on one line."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def csv_seconds(rows: list[dict], where: Path) -> list[float]:
    """The runner's own cost of a generation's row: format it, append it to metrics.csv (flushed, fsynced)."""
    from cone_mj.rundir.metrics import MetricsFile, format_row

    columns = list(rows[0])
    out, file = [], MetricsFile.create(where / "metrics.csv", columns)
    for row in rows:
        started = time.perf_counter()
        file.append(format_row(row, columns))
        out.append(time.perf_counter() - started)
    return out


def logger_seconds(name: str, rows: list[dict], config: dict, where: Path) -> tuple[list[float], float]:
    """(each generation's time in the logger, its start time): the hub the runner uses, fed the rows."""
    from cone_mj.experiment import loggers

    run_dir = where / "runs" / f"bench_{name}"
    run_dir.mkdir(parents=True)
    config = {**config, "logger": {**config.get("logger", {}), name: True}}
    started = time.perf_counter()
    hub = loggers.start(config, run_dir)
    opened = time.perf_counter() - started
    if name not in hub.sinks:
        raise SystemExit(f"loggers.py: error: logger={name} did not start (see the warning above)")
    for row in rows:
        hub.generation(row)
    seconds = hub.seconds[name]
    hub.close(True)
    return seconds, opened


def main(argv=None) -> dict:
    ap = Parser(prog="loggers.py", description=__doc__.splitlines()[0])
    ap.add_argument(
        "--from", dest="source", type=Path, default=SOURCE, help="a run directory (metrics.csv, config.yaml)"
    )
    ap.add_argument("--generations", type=int, default=50, help="rows replayed (the run's first ones)")
    ap.add_argument("--loggers", nargs="*", default=list(LOGGERS), choices=LOGGERS)
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    from cone_mj.rundir import metrics

    rows = metrics.read(args.source / "metrics.csv")[: args.generations]
    if not rows:
        ap.error(f"{args.source}/metrics.csv has no rows")
    config = yaml.safe_load((args.source / "config.yaml").read_text())
    generation = statistics.median(float(r["seconds"]) for r in metrics.read(args.source / "metrics.csv"))
    result = {
        "source": str(args.source.relative_to(ROOT) if args.source.is_relative_to(ROOT) else args.source),
        "generations": len(rows),
        "columns": len(rows[0]),
        "lab_generation_seconds_median": generation,
        "loggers": {},
    }
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.loggers:
            where = Path(tmp) / name
            where.mkdir()
            if name == "csv":
                seconds, opened = csv_seconds(rows, where), 0.0
            else:
                seconds, opened = logger_seconds(name, rows, config, where)
            median = statistics.median(seconds)
            result["loggers"][name] = {
                "median_ms": median * 1e3,
                "max_ms": max(seconds) * 1e3,
                "share_of_generation": median / generation,
                "start_seconds": opened,
            }
    print(f"lab generation (median of {args.source.name}/metrics.csv seconds): {generation:.2f} s")
    print("| logger | median ms / generation | max ms | share of a lab generation | start s |")
    print("|---|---|---|---|---|")
    for name, r in result["loggers"].items():
        print(
            f"| {name} | {r['median_ms']:.2f} | {r['max_ms']:.2f} | {100 * r['share_of_generation']:.3f} % | "
            f"{r['start_seconds']:.1f} |"
        )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {args.out}", file=sys.stderr)
    return result


if __name__ == "__main__":
    main()
