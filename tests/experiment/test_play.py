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
