"""Every script under benchmarks/ runs at a tiny size and writes its JSON (they are not imported elsewhere, so
nothing else notices when a rename breaks one: capture_agreement.py read `.team` after it became `.capture`)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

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
    "random_baseline": ["--teams", "2", "protocol=smoke", "protocol.iterations=10", "protocol.n_epochs=1"],
    "gpu": ["--physics", "planar", "--team-types", "2", "--nworld", "2", "--iterations", "2", "--cpu-sims", "2",
            "--cpu-iterations", "2"],
    "warp_agreement": ["--physics", "planar", "--team-types", "2", "--epochs", "2", "--iterations", "10",
                       "--teams", "3", "--trajectory-worlds", "1"],
}
WARP = {"gpu", "warp_agreement"}  # MuJoCo Warp compiles kernels on first use: marker gpu (tests/conftest.py)


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.gpu) if n in WARP else n for n in sorted(ARGS)])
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
