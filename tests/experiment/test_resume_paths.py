"""`resume=` takes any path a shell gives (spaces, quotes, non-ASCII, `$`), and the "continue with:" line a
stopped run or sweep prints is pasteable as printed: each is run here through bash (issue 36 case 4)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from cone_mj.experiment.stopping import resume_command
from cone_mj.experiment.sweeps import hydra_quote
from tests.experiment.helpers import cli
from tests.rundir.test_interrupts import ARGS, Points, _reference, _result, _same

NAMES = ["with space", "it's", 'say "hi"', "naïve 日本", "$HOME and `x` \\ back", "-dash"]


def _bash(line: str, cwd) -> subprocess.CompletedProcess:
    """Run a printed command line as a user pasting it would: through bash, cone-mj on the PATH."""
    env = {**os.environ, "PATH": f"{os.path.dirname(sys.executable)}:{os.environ['PATH']}"}
    return subprocess.run(["bash", "-c", line], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return _reference(tmp_path_factory.mktemp("reference"), ARGS)[0]


def test_the_printed_line_of_a_run_in_an_odd_directory_runs_through_a_shell(
    reference, tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)
    run_dir = tmp_path / " ".join(NAMES)
    with monkeypatch.context() as mp:
        Points(mp, 20, False, signal.SIGINT)
        code, _, err = cli(capsys, *ARGS, f"hydra.run.dir={hydra_quote(run_dir)}")
    assert code == 130 and run_dir.is_dir(), err
    last = err.strip().splitlines()[-1]
    assert last == f"cone-mj: interrupted; continue with: {resume_command(run_dir)}"
    done = _bash(last.partition("continue with: ")[2], tmp_path)
    assert done.returncode == 0, done.stderr
    _same(_result(run_dir), reference)


@pytest.mark.parametrize("name", NAMES)
def test_resume_takes_the_path_as_a_shell_gives_it_or_quoted_as_hydra_quotes(
    reference, tmp_path, monkeypatch, capsys, name
):
    monkeypatch.chdir(tmp_path)
    run_dir = tmp_path / name / "run"
    run_dir.parent.mkdir()
    with monkeypatch.context() as mp:
        Points(mp, 25, True, signal.SIGTERM)
        assert cli(capsys, *ARGS, f"hydra.run.dir={hydra_quote(run_dir)}")[0] == 143
    code, out, err = cli(capsys, f"resume={run_dir}")  # e.g. cone-mj resume="with space/run"
    assert code == 0, err
    _same(_result(run_dir), reference)
    relative = run_dir.relative_to(tmp_path)
    for given in (str(relative), hydra_quote(relative)):  # and cone-mj "resume='with space/run'"
        code, out, err = cli(capsys, f"resume={given}")
        assert code == 0 and "already finished" in out, err


def test_the_printed_line_of_a_sweep_in_an_odd_directory_runs_through_a_shell(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    sweep = tmp_path / 'sweep, it\'s "odd" ü'
    args = ["-m", *[a for a in ARGS if not a.startswith("seed=")], "seed=4,5"]
    with monkeypatch.context() as mp:
        Points(mp, 60, False, signal.SIGTERM)  # in the second job
        code, _, err = cli(capsys, *args, f"hydra.sweep.dir={hydra_quote(sweep)}")
    assert code == 143, err
    last = err.strip().splitlines()[-1]
    assert last == f"cone-mj: terminated (SIGTERM); continue with: {resume_command(sweep)}"
    done = _bash(last.partition("continue with: ")[2], tmp_path)
    assert done.returncode == 0, done.stderr
    assert "complete, skipped" in done.stdout
    _same(_result(sweep / "0_cone_team2_seed4"), _reference(tmp_path / "ref", ARGS)[0])


def test_a_missing_directory_with_an_odd_name_is_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, "resume=no such ü 'dir'")
    assert code == 2 and err.count("\n") == 1 and "no such run directory" in err, err
