"""Every script under benchmarks/ runs at a tiny size and writes its JSON (they are not imported elsewhere, so
nothing else notices when a rename breaks one: capture_agreement.py read `.team` after it became
`.capture`)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


def load(name: str):
    spec = importlib.util.spec_from_file_location(f"bench_{name}", BENCH / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_benchmark_is_covered_here():
    scripts = {p.stem for p in BENCH.glob("*.py")}
    assert scripts == set(ARGS), f"benchmarks without a test here: {sorted(scripts - set(ARGS))}"


ARGS = {
    "throughput": ["--team-types", "2", "--iterations", "3", "--sims", "2", "--repeats", "1"],
    "evaluations": ["--teams", "2", "--epochs", "1", "--iterations", "3", "--workers", "1"],
    "capture_agreement": ["--team-types", "2", "--epochs", "2", "--iterations", "20"],
    "behaviour_stats": ["--teams", "2", "--epochs", "1", "--iterations", "10"],
    "simd_kernels": ["--no-golden"],
    "regime": ["--tiny", "--protocols", "smoke", "--tasks", "pursuit:2"],
    "credit": ["--tiny", "--methods", "cne", "mesp"],
    "loggers": ["--generations", "2"],
    "problem": ["--teams", "2", "--rounds", "2"],
    "random_baseline": ["--teams", "2", "protocol=smoke", "protocol.iterations=10", "protocol.n_epochs=1"],
    "gpu": [
        "--physics",
        "planar",
        "--team-types",
        "2",
        "--nworld",
        "2",
        "--iterations",
        "2",
        "--cpu-sims",
        "2",
        "--cpu-iterations",
        "2",
    ],
    "warp_agreement": [
        "--physics",
        "planar",
        "--team-types",
        "2",
        "--epochs",
        "2",
        "--iterations",
        "10",
        "--teams",
        "3",
        "--trajectory-worlds",
        "1",
    ],
}
WARP = {"gpu", "warp_agreement"}  # MuJoCo Warp compiles kernels on first use: marker gpu (tests/conftest.py)


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=pytest.mark.gpu) if n in WARP else n for n in sorted(ARGS)]
)
def test_benchmark_runs_small_and_writes_json(name, tmp_path, capsys):
    out = tmp_path / f"{name}.json"
    args = ARGS[name]
    if name == "random_baseline":
        args = ["--out", str(out), *args]
    else:
        args = [*args, "--out", str(out)]
    load(name).main(args)
    data = json.loads(out.read_text())
    assert data, f"{name} wrote an empty JSON"
    assert capsys.readouterr().out.strip(), f"{name} printed nothing"


def test_credit_icc_and_spearman_against_known_values():
    credit = load("credit")
    x = np.arange(10.0)[:, None].repeat(2, axis=1)
    assert credit.icc1(x) == 1.0 and credit.spearman(x[:, 0], x[:, 1]) == pytest.approx(1.0)
    # one-way ICC(1) of a textbook table (Shrout & Fleiss 1979, 6 targets x 4 judges): 0.17
    sf = np.array(
        [[9, 2, 5, 8], [6, 1, 3, 2], [8, 4, 6, 8], [7, 1, 2, 6], [10, 5, 6, 9], [6, 2, 4, 7]], float
    )
    assert credit.icc1(sf) == pytest.approx(0.17, abs=0.005)
    rng = np.random.default_rng(0)
    assert abs(credit.icc1(rng.normal(size=(4000, 2)))) < 0.05


def test_credit_reads_every_rule_from_the_same_evaluations(tmp_path):
    data = load("credit").main(["--tiny", "--methods", "ccga", "--out", str(tmp_path / "c.json")])
    rules = {r["credit"]: r for r in data["rows"]}
    assert set(rules) == {"focal", "participations"}
    # one evaluation per round for both
    assert rules["focal"]["seconds"] == rules["participations"]["seconds"]
