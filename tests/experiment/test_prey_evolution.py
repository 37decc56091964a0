"""The prey-evolution command: a tiny run writes loadable weights, metadata and a card."""

import json

from cone_mj.control import load_prey_weights
from cone_mj.experiment.prey_evolution import main


def test_tiny_prey_evolution_writes_weights_and_figures(tmp_path):
    args = [
        "--generations",
        "2",
        "--population",
        "20",
        "--epochs",
        "1",
        "--iterations",
        "30",
        "--select-last",
        "2",
        "--select-seeds",
        "2",
        "--test-seeds",
        "2",
        "--workers",
        "0",
        "--out",
        str(tmp_path),
    ]
    assert main(args) == 0
    net = load_prey_weights(tmp_path / "evolved_prey.npz")
    assert net.w_hidden.shape == (5, 8)
    meta = json.loads((tmp_path / "evolved_prey.json").read_text())
    assert meta["command"].startswith("python -m cone_mj.experiment.prey_evolution --generations 2")
    assert len(meta["history"]) == 2 and 0.0 <= meta["evasion"]["evolved_free_share"] <= 1.0
    assert "Braitenberg" in (tmp_path / "README.md").read_text()
    assert len((tmp_path / "evolved_prey.progress.jsonl").read_text().splitlines()) == 2


def test_bad_population_is_refused(tmp_path, capsys):
    assert main(["--population", "5", "--out", str(tmp_path / "x")]) == 2
    assert "population_size=5" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
