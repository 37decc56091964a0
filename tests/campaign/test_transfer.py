"""python -m cone_mj.campaign.transfer RUN_DIR: a smoke run's best team in both physics."""

import json

import pytest

from cone_mj.campaign import transfer
from tests.experiment.helpers import run as cone_mj


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    """A real smoke run (CONE, team type 2, 3 generations), made once for this module."""
    root = tmp_path_factory.mktemp("transfer")
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(root)
        assert cone_mj("protocol=smoke", "workers=0", "+protocol.method_params.init_low=-1.0") == 0
    (run,) = (root / "runs").iterdir()
    return run


def test_transfer_evaluates_the_best_team_in_both_physics(smoke_run, capsys):
    assert transfer.main([str(smoke_run)]) == 0
    out = capsys.readouterr().out
    assert "wheels (trained)" in out and "planar" in out and "transfer ratio" in out
    result = json.loads((smoke_run / "transfer.json").read_text())
    trained, other = result["rows"]
    assert (trained["physics"], other["physics"]) == ("wheels", "planar")
    test = json.loads((smoke_run / "summary.json").read_text())["test"]
    # the trained physics reproduces summary.json's held-out test (same seeds, same evaluator)
    assert trained["capture_fitness"] == pytest.approx(test["capture_fitness"])
    assert trained["fitness"] == pytest.approx(test["fitness"])


def test_transfer_of_a_directory_that_is_no_run_is_one_line(tmp_path, capsys):
    assert transfer.main([str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "RUN_DIR=" in err and "config.yaml and best_team.npz" in err
