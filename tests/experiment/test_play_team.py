"""`python -m cone_mj.play --team RUN_DIR`: a run's best team replayed to a playable MP4 and a PNG; bad input
gives one line, exit 2 and nothing written."""

import numpy as np
import pytest

from cone_mj.play import main


def make_smoke_run(where):
    """A one-generation smoke run (about 3 s) made in `where`; its run directory."""
    from tests.experiment.helpers import run as cli

    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(where)
        cli("protocol=smoke", "workers=0", "protocol.generations=1")
    (run,) = (where / "runs").iterdir()
    return run


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    return make_smoke_run(tmp_path_factory.mktemp("smoke"))


def test_the_video_command_writes_a_playable_mp4_with_a_frame_per_iteration_and_a_png(
    smoke_run, tmp_path, capsys
):
    import imageio.v3 as iio
    import matplotlib.image as mpimg

    out = tmp_path / "v" / "capture.mp4"
    assert main(["--team", str(smoke_run), "--video", str(out), "--iterations", "15", "--epochs", "2"]) == 0
    assert "video: " in capsys.readouterr().out
    video = iio.imread(out)
    assert video.shape == (30, 512 + 48, 512, 3)  # 2 epochs x 15 iterations; the arena and a text panel below
    assert video[10].std() > 10  # a picture, not a blank frame
    png = mpimg.imread(out.with_suffix(".png"))
    assert png.shape[:2] == (560, 512) and png[..., :3].std() > 0.05
    assert sorted(p.name for p in out.parent.iterdir()) == ["capture.mp4", "capture.png"]  # no temporary left


def test_the_default_output_is_a_play_directory_with_a_summary(smoke_run, tmp_path):
    import json

    runs = tmp_path / "runs"
    assert main(["--team", str(smoke_run), "--iterations", "5", "--runs", str(runs)]) == 0
    (out,) = runs.iterdir()
    assert sorted(p.name for p in out.iterdir()) == ["capture.mp4", "capture.png", "summary.json"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["frames"] == 5 and summary["task"] == "pursuit/team_type_2"


def test_a_captured_prey_turns_green_and_the_counter_runs(smoke_run):
    from cone_mj.analysis.video import frames, load_best_team, replay

    ev, res = replay(load_best_team(smoke_run), [3], epochs=1, iterations=4)
    res.trace["captured"][2:] = True  # a capture from iteration 2 on, to see the marking
    shots = [f for _, _, f in frames(ev, res, size=256)]
    green = [
        int(((f[:256, :, 1] > 150) & (f[:256, :, 0] < 100) & (f[:256, :, 2] < 100)).sum()) for f in shots
    ]
    assert green[0] == green[1] == 0 and min(green[2:]) > 20, green


def test_bad_input_gives_one_line_exit_2_and_writes_nothing(smoke_run, tmp_path, capsys):
    bad_team = tmp_path / "bad_team"
    bad_team.mkdir()
    for f in ("config.yaml",):
        (bad_team / f).write_bytes((smoke_run / f).read_bytes())
    with np.load(smoke_run / "best_team.npz", allow_pickle=False) as f:
        fields = {k: f[k] for k in f.files}
    np.savez(bad_team / "best_team.npz", **{**fields, "team": np.zeros((2, 144))})  # 2 predators, not 3
    out = tmp_path / "out" / "v.mp4"
    cases = [
        (["--team", str(smoke_run), "--epochs", "0"], "--epochs=0 is not allowed"),
        (["--team", str(smoke_run), "--epochs", "0", "--video", str(out)], "--epochs=0 is not allowed"),
        (["--team", str(bad_team)], "a team of shape (2, 144) is not allowed"),
        (["--team", str(tmp_path)], "not a cone_mj run directory"),
        (["--team", str(tmp_path / "nope")], "no such run directory"),
        (["--team", str(smoke_run), "--team-type", "3"], "--team-type is not allowed with --team"),
        (["--video", str(out)], "--video is not allowed without --team"),
        (["--team", str(smoke_run), "--video", str(tmp_path / "out" / "v.gif")], "it must be an .mp4 file"),
    ]
    for args, expect in cases:
        assert main([*args, "--runs", str(tmp_path / "runs")]) == 2, args
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and expect in err, (args, err)
    assert not (tmp_path / "out").exists() and not (tmp_path / "runs").exists()


def test_huge_iterations_with_a_team_exit_2_and_reserve_no_directory(smoke_run, tmp_path, capsys):
    """issue 20: it filmed for minutes with no output and left an empty run directory."""
    runs = tmp_path / "runs"
    assert main(["--team", str(smoke_run), "--iterations", "100000000", "--runs", str(runs)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--iterations=100000000 is not allowed" in err, err
    assert not runs.exists()
