"""A best_team.npz cut in half (issue 20): cone-mj-report and `play --team` say so in one line instead of a
BadZipFile traceback."""

import shutil

from cone_mj.analysis.report import main as report
from cone_mj.play import main as play


def _cut(sweep, where):
    (run,) = [p for p in sweep.iterdir() if p.name.endswith("_cone_team2_seed0")]
    copy = where / "cut"
    cone = copy / run.name
    shutil.copytree(run, cone, symlinks=True)
    team = cone / "best_team.npz"
    team.write_bytes(team.read_bytes()[: team.stat().st_size // 2])
    return copy, cone


def test_the_report_names_the_cut_file_in_one_line(sweep, tmp_path, capsys):
    copy, cone = _cut(sweep, tmp_path)
    code = report([str(copy), "--out", str(tmp_path / "rep")])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "BadZipFile" not in err, err
    lines = [x for x in err.splitlines() if "best_team.npz" in x]
    assert lines and "cut short or damaged" in lines[0], err
    assert code in (0, 2)


def test_play_team_names_the_cut_file_in_one_line(sweep, tmp_path, capsys):
    _, cone = _cut(sweep, tmp_path)
    assert play(["--team", str(cone), "--iterations", "5", "--runs", str(tmp_path / "runs")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "best_team.npz" in err and "cut short or damaged" in err, err
    assert not (tmp_path / "runs").exists()
