"""The golden runs: short fixed runs whose metrics must equal committed files bit for bit.

An upgrade of mujoco, numpy or dm_control that changes physics or numerics fails here, naming the versions
that differ from the golden files'. After checking that the change is wanted (docs/reproducibility.md),
re-bless with `make bless` (this file run as a script: `python tests/test_golden.py --bless`).
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import pytest

GOLDEN = Path(__file__).resolve().parent / "golden"
# CONE on team type 2, seed 0, smoke scale, with lab's approach term so that every position counts (its
# default credit, participations; planar-focal: the paper's focal credit)
BASE = [
    "method=cone",
    "seed=0",
    "protocol=smoke",
    "protocol.generations=2",
    "protocol.approach_weight=0.3",
    "protocol.approach_rule=closest_k",
    "workers=0",
    "render=false",
]
RUNS = {
    "wheels": [*BASE, "protocol.physics=wheels"],
    "planar": [*BASE, "protocol.physics=planar"],
    # the paper's literal credit (CONE's default before participations): every focal run stays as it was
    "planar-focal": [*BASE, "protocol.physics=planar", "method.params.credit=focal"],
}
SUMMARY_KEYS = ("best_fitness", "best_generation", "test", "evaluations")


def _run(name: str, out: Path) -> Path:
    from tests.experiment.helpers import run

    run_dir = out / name
    code = run(*RUNS[name], f"hydra.run.dir={run_dir}")
    assert code == 0, f"golden run {name} failed (exit {code})"
    return run_dir


def _rows(run_dir: Path) -> list[dict[str, str]]:
    """metrics.csv as text cells (the exact float reprs), without the wall-clock columns."""
    from cone_mj.rundir.metrics import WALL_COLUMNS

    with open(run_dir / "metrics.csv", newline="") as f:
        return [{k: v for k, v in row.items() if k not in WALL_COLUMNS} for row in csv.DictReader(f)]


def _record(run_dir: Path) -> dict:
    summary = json.loads((run_dir / "summary.json").read_text())
    return {
        "rows": _rows(run_dir),
        "summary": {k: summary.get(k) for k in SUMMARY_KEYS},
        "versions": json.loads((run_dir / "versions.json").read_text()),
    }


def version_drift(golden: dict, now: dict) -> str:
    keys = ("mujoco", "dm_control", "numpy", "python", "cone_mj")
    diff = [
        f"{k} {golden.get(k)} (golden) vs {now.get(k)} (now)" for k in keys if golden.get(k) != now.get(k)
    ]
    return (
        "; ".join(diff) if diff else "the same versions as the golden file (so the code changed the numbers)"
    )


@pytest.mark.parametrize("name", sorted(RUNS))
def test_golden_run_is_bit_identical(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    golden = json.loads((GOLDEN / f"{name}.json").read_text())
    now = _record(_run(name, tmp_path))
    why = version_drift(golden["versions"], now["versions"])
    for i, (want, got) in enumerate(zip(golden["rows"], now["rows"], strict=False)):
        diff = [k for k in want if want[k] != got.get(k)]
        assert not diff, (
            f"golden run {name}: generation {i} differs at {diff[:5]} "
            f"(e.g. {diff[0]} {got.get(diff[0])} vs golden {want[diff[0]]}); {why}; "
            f"if the change is intended, re-bless with `make bless` (docs/reproducibility.md)"
        )
    assert len(now["rows"]) == len(golden["rows"]), f"golden run {name}: {len(now['rows'])} rows; {why}"
    assert now["summary"] == golden["summary"], f"golden run {name}: summary differs; {why}"


def test_version_drift_names_each_differing_version():
    msg = version_drift({"mujoco": "4.0.1", "numpy": "2.4.6"}, {"mujoco": "4.1.0", "numpy": "2.4.6"})
    assert "mujoco 4.0.1 (golden) vs 4.1.0 (now)" in msg and "numpy" not in msg


def bless() -> None:
    """Re-run the golden runs and overwrite tests/golden/*.json (only after checking the change is wanted)."""
    import tempfile

    GOLDEN.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for name in sorted(RUNS):
            rec = _record(_run(name, Path(tmp)))
            rec["command"] = "cone-mj " + " ".join(RUNS[name])
            (GOLDEN / f"{name}.json").write_text(json.dumps(rec, indent=1) + "\n")
            v = rec["versions"]
            print(
                f"blessed {GOLDEN / name}.json: mujoco {v['mujoco']}, dm_control {v['dm_control']}, "
                f"numpy {v['numpy']}, python {v['python']}"
            )


if __name__ == "__main__":
    if sys.argv[1:] != ["--bless"]:
        sys.exit("usage: python tests/test_golden.py --bless   (re-blesses tests/golden/*.json)")
    bless()
