"""A resume that finds metrics.csv emptied or not matching its checkpoint refuses in one line before it writes
anything: no header, no truncated half line (issue 36 case 8: a header was written first)."""

from __future__ import annotations

import pytest

from cone_mj.rundir.metrics import MetricsFile, header
from tests.experiment.helpers import SMOKE, cli

COLS = ["generation", "best_fitness"]


@pytest.mark.parametrize(
    "text",
    ["", "generation,best", header(COLS) + "0,1.0\n1,2.", header(["other"]) + "0\n"],
    ids=["empty", "half-header", "half-line-too-few", "foreign"],
)
def test_a_metrics_file_that_does_not_fit_the_checkpoint_is_refused_untouched(tmp_path, text):
    path = tmp_path / "metrics.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match="foreign or damaged"):
        MetricsFile.reopen(path, COLS, rows=3, last_row="2,3.0\n")
    assert path.read_text() == text


def test_an_emptied_first_generation_is_told_again_from_the_checkpoint(tmp_path):
    path = tmp_path / "metrics.csv"
    path.write_text("")
    m = MetricsFile.reopen(path, COLS, rows=1, last_row="0,1.0\n")
    assert path.read_text() == header(COLS) + "0,1.0\n" and m.rows == 1


def test_resume_of_a_run_with_an_emptied_metrics_file_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli(capsys, *SMOKE, "protocol.generations=2", "protocol.iterations=1", "hydra.run.dir=run")[0] == 0
    (tmp_path / "run" / "metrics.csv").write_text("")
    before = {p: p.read_bytes() for p in (tmp_path / "run").rglob("*") if p.is_file() and p.name != ".lock"}
    code, _, err = cli(capsys, "resume=run")
    assert code == 2 and err.count("\n") == 1 and "metrics.csv is empty but the checkpoint has 2" in err, err
    assert {
        p: p.read_bytes() for p in (tmp_path / "run").rglob("*") if p.is_file() and p.name != ".lock"
    } == before
