"""Shared helpers of the experiment-runner tests: running the CLI, reading run directories."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path
from unittest import mock

import numpy as np

from cone_mj.experiment.cli import main
from cone_mj.rundir.metrics import WALL_COLUMNS

ROOT = Path(__file__).resolve().parents[2]
# the cheapest real runs: CONE, team type 2, smoke protocol (24 genotypes per population, 50-iteration
# epochs), without the figures of the run's end (test_render_outputs.py tests those)
SMOKE = ["protocol=smoke", "workers=0", "render=false"]


def run(*args: str) -> int:
    """Run `cone-mj args` in this process, its command line in sys.argv as a shell gives it (the CLI reads the
    process's own command line, as Hydra does); the exit code."""
    with mock.patch.object(sys, "argv", ["cone-mj", *args]):
        return main()


def cli(capsys, *args: str) -> tuple[int, str, str]:
    """Run `cone-mj args` in this process: (exit code, stdout, stderr)."""
    capsys.readouterr()
    code = run(*args)
    out = capsys.readouterr()
    return code, out.out, out.err


def cli_process(cwd, *args: str, **kwargs) -> subprocess.Popen:
    """`python -m cone_mj args` as a child process (for SIGKILL)."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen(
        [sys.executable, "-m", "cone_mj", *args],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kwargs,
    )


def run_dirs(root: Path) -> list[Path]:
    """Run directories under root/runs (excluding multirun sweeps)."""
    runs = Path(root) / "runs"
    return sorted(p for p in runs.iterdir() if p.is_dir() and p.name != "multirun") if runs.is_dir() else []


def metrics_without_wall_time(run_dir: Path) -> list[dict]:
    with open(Path(run_dir) / "metrics.csv", newline="") as f:
        return [{k: v for k, v in row.items() if k not in WALL_COLUMNS} for row in csv.DictReader(f)]


def best_team(run_dir: Path) -> dict:
    with np.load(Path(run_dir) / "best_team.npz", allow_pickle=False) as f:
        return {k: f[k] for k in f.files}


def same_results(a: Path, b: Path) -> None:
    """Assert two run directories hold identical metrics (but wall time) and best teams."""
    ma, mb = metrics_without_wall_time(a), metrics_without_wall_time(b)
    assert len(ma) == len(mb) > 0
    assert ma == mb
    ta, tb = best_team(a), best_team(b)
    assert ta.keys() == tb.keys()
    for k in ta:
        assert np.array_equal(ta[k], tb[k]), k
