"""A damaged or foreign best_team.npz (issues 20 and 36): cone-mj-report leaves that run out with one warning
line naming the file and what is wrong with it, and writes the report for the rest; `play --team` says it in
one line. Never numpy's BadZipFile traceback or its "contains pickled (object) data ... allow_pickle" (an
invitation to load the file unsafely): nothing in a best_team.npz is ever unpickled."""

import re
import shutil
import zipfile

import numpy as np
import pytest

from cone_mj.analysis.report import main as report
from cone_mj.play import main as play
from cone_mj.rundir.best_team import read_best_team


def _half(team):
    team.write_bytes(team.read_bytes()[: team.stat().st_size // 2])


def _junk(team):
    team.write_bytes(b"not an npz at all, just text " * 20)  # numpy would try to unpickle it


def _pickled(team):
    with np.load(team, allow_pickle=False) as f:
        fields = {k: f[k] for k in f.files}
    np.savez(team, **{**fields, "team": np.array([{"genes": 1}], dtype=object)})


def _foreign(team):
    np.savez(team, weights=np.zeros((3, 4)))


def _empty(team):
    team.write_bytes(b"")


def _text_team(team):
    with np.load(team, allow_pickle=False) as f:
        fields = {k: f[k] for k in f.files}
    np.savez(team, **{**fields, "team": np.array(["a", "b"])})


def _zip_of_text(team):
    with zipfile.ZipFile(team, "w") as z:
        for name in ("team", "fitness", "generation"):
            z.writestr(f"{name}.npy", "hello")


DAMAGE = {  # how -> what the line says
    "cut": (_half, "cut short or damaged"),
    "junk": (_junk, "it is not an .npz archive"),
    "pickled": (_pickled, "its team entry holds Python objects (pickled data)"),
    "foreign": (_foreign, "it holds no team, fitness, generation"),
    "empty": (_empty, "it is empty"),
    "text team": (_text_team, "its team entry is not numbers"),
    "zip of text": (_zip_of_text, "its team entry is not a .npy array"),
}


def _copy(sweep, where):
    copy = where / "copy"
    shutil.copytree(sweep, copy, symlinks=True)
    shutil.rmtree(copy / "report", ignore_errors=True)
    return copy, {
        p.name.split("_")[1]: p for p in copy.iterdir() if p.is_dir() and (p / "config.yaml").is_file()
    }


def _clean(err):
    assert "Traceback" not in err and "BadZipFile" not in err and "allow_pickle" not in err, err


@pytest.mark.parametrize("how", DAMAGE)
def test_read_best_team_says_what_is_wrong(sweep, tmp_path, how):
    damage, says = DAMAGE[how]
    run = tmp_path / "run"
    run.mkdir()
    shutil.copy(next(sweep.glob("*_cone_team2_seed0")) / "best_team.npz", run / "best_team.npz")
    damage(run / "best_team.npz")
    with pytest.raises(ValueError, match=re.escape(says)) as e:
        read_best_team(run)
    assert "\n" not in str(e.value) and "allow_pickle" not in str(e.value)


def test_the_report_leaves_each_damaged_team_s_run_out_and_reports_the_rest(sweep, tmp_path, capsys):
    copy, runs = _copy(sweep, tmp_path)
    damaged = {"ccga": "junk", "mesp": "pickled", "cne": "cut"}
    for method, how in damaged.items():
        DAMAGE[how][0](runs[method] / "best_team.npz")
    code = report([str(copy), "--out", str(tmp_path / "rep")])
    err = capsys.readouterr().err
    _clean(err)
    assert code == 0, err
    for method, how in damaged.items():
        (line,) = [x for x in err.splitlines() if f"left out {runs[method]}:" in x]
        assert (
            f"{runs[method] / 'best_team.npz'} is damaged or not a best team" in line
            and DAMAGE[how][1] in line
        )
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "**Left out of this report**" in text and "## Roles of the fittest teams" in text
    reported = (tmp_path / "rep" / "runs.csv").read_text()
    assert str(runs["cone"]) in reported and not any(str(runs[m]) in reported for m in damaged)


def test_a_report_of_only_damaged_teams_is_one_line_exit_2(sweep, tmp_path, capsys):
    copy, runs = _copy(sweep, tmp_path)
    _junk(runs["cone"] / "best_team.npz")
    code = report([str(runs["cone"]), "--out", str(tmp_path / "rep"), "--no-baselines"])
    err = capsys.readouterr().err
    _clean(err)
    assert code == 2 and err.strip().splitlines()[-1].startswith("cone-mj-report: error: ")
    assert "best_team.npz is damaged or not a best team" in err and not (tmp_path / "rep").exists()


@pytest.mark.parametrize("how", DAMAGE)
def test_play_team_names_the_damaged_file_in_one_line(sweep, tmp_path, capsys, how):
    copy, runs = _copy(sweep, tmp_path)
    damage, says = DAMAGE[how]
    damage(runs["cone"] / "best_team.npz")
    assert play(["--team", str(runs["cone"]), "--iterations", "5", "--runs", str(tmp_path / "runs")]) == 2
    err = capsys.readouterr().err.strip()
    _clean(err)
    assert err.count("\n") == 0 and str(runs["cone"] / "best_team.npz") in err and says in err, err
    assert not (tmp_path / "runs").exists()
