"""`python -m cone_mj.play`: one epoch, a run directory with trajectory, top view and summary."""

import json

import numpy as np

from cone_mj.play import main, play


def test_play_writes_trajectory_png_and_summary(tmp_path):
    out, fitness = play(team_type=2, seed=1, runs=tmp_path, arena_side=1.0, iterations=60)
    with np.load(out / "trajectory.npz", allow_pickle=False) as f:
        assert f["qpos"].shape[0] == 60 and f["pose"].shape == (60, 4, 3)
        assert list(f["names"]) == ["predator_0", "predator_1", "predator_2", "prey_0"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["team_fitness"] == fitness and summary["task"] == "pursuit/team_type_2"
    import matplotlib.image as mpimg

    img = mpimg.imread(out / "top.png")
    assert img.shape[0] > 300 and img[..., :3].std() > 0.05  # a real picture, not a blank frame


def test_bad_team_type_exits_2_and_writes_nothing(tmp_path, capsys):
    assert main(["--team-type", "11", "--runs", str(tmp_path)]) == 2
    assert "team_type=11 is not allowed" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_bad_seed_or_prey_file_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    from tests.world.test_prey_files import bad_prey_files

    files = bad_prey_files(tmp_path)
    runs = tmp_path / "runs"
    for args, expect in (
        (["--seed", "-1"], "seed=-1 is not allowed"),
        (["--seed", str(2**64)], "below 2**64"),
        (["--prey", str(files["truncated"])], "is damaged or truncated"),
        (["--prey", str(files["nan"])], "non-finite weights"),
    ):
        assert main([*args, "--runs", str(runs), "--iterations", "5"]) == 2, args
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and expect in err, err
    assert not runs.exists()


def test_a_failure_while_writing_leaves_no_run_directory(tmp_path, monkeypatch, capsys):
    import cone_mj.world.render as render

    def no_gl(*a, **k):
        raise RuntimeError("an OpenGL platform library has not been loaded into this process")

    monkeypatch.setattr(render, "render", no_gl)
    assert main(["--runs", str(tmp_path), "--iterations", "5"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "set MUJOCO_GL=egl" in err
    assert not any(tmp_path.iterdir())


def test_huge_iterations_exit_2_with_one_line_and_write_nothing(tmp_path, capsys):
    """issue 20: --iterations 100000000 ran for minutes with no output."""
    runs = tmp_path / "runs"
    assert main(["--iterations", "100000000", "--runs", str(runs)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--iterations=100000000 is not allowed" in err and "1-10000" in err, err
    assert not runs.exists()
