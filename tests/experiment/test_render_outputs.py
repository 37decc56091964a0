"""The figures at the end of a run: curves.png, capture.mp4 and capture.png (render=true, the default), none
of them with render=false, and a drawing that fails costs one warning line, never the run."""

from __future__ import annotations

import json

import imageio_ffmpeg
import numpy as np

from cone_mj.core.seeds import heldout_seeds
from cone_mj.experiment.summary import format_summary
from tests.experiment.helpers import cli, run_dirs

# render is on by default; a generation of 1 epoch x 20 iterations a lifetime
TINY = ["protocol=smoke", "workers=0", "protocol.generations=1", "protocol.iterations=20"]
FIGURES = ("curves.png", "capture.mp4", "capture.png")
PNG = b"\x89PNG\r\n\x1a\n"


def _run(tmp_path, monkeypatch, capsys, *args):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *TINY, *args)
    (run,) = run_dirs(tmp_path)
    return code, out, err, run, json.loads((run / "summary.json").read_text())


def test_a_run_draws_its_curves_and_films_its_best_team(tmp_path, monkeypatch, capsys):
    code, out, err, run, summary = _run(tmp_path, monkeypatch, capsys, "seed=1")
    assert code == 0 and err == "", err
    for name in FIGURES:
        assert (run / name).is_file() and (run / name).stat().st_size > 1000, name
        assert name in summary["files"]
    assert (run / "curves.png").read_bytes()[:8] == PNG and (run / "capture.png").read_bytes()[:8] == PNG
    assert not [p.name for p in run.iterdir() if ".part" in p.name]  # written whole
    shown, test = summary["render"], summary["test"]
    # the rendered lifetime: the first held-out one in which the best team captures, else the first
    per = test["capture_per_lifetime"]
    assert len(per) == test["lifetimes"] == 10 and sum(c > 0 for c in per) == test["lifetimes_with_capture"]
    lifetime = next((i for i, c in enumerate(per) if c > 0), 0)
    assert shown["lifetime"] == lifetime and shown["seed"] == int(heldout_seeds(1)[lifetime])
    assert shown["captures"] == (per[lifetime] > 0)  # the replay shows what the held-out test measured
    assert (shown["first_capture"] is not None) == shown["captures"]
    # one frame per iteration of the lifetime: 1 epoch x 20 iterations
    assert shown["frames"] == 20
    reader = imageio_ffmpeg.read_frames(str(run / "capture.mp4"))
    meta = next(reader)
    frames = sum(1 for _ in reader)
    assert frames == shown["frames"], (frames, meta)
    assert tuple(meta["size"]) == (shown["size"], shown["size"] + 48)  # the arena and its text panel
    # the final lines name the three files, and the lifetime's capture (or that it has none)
    [line] = [line for line in out.splitlines() if line.startswith("figures: ")]
    assert all(name in line for name in FIGURES) and str(run) in line
    assert f"held-out lifetime {lifetime + 1} of 10" in line
    assert ("first capture at epoch" in line) == shown["captures"]
    assert ("no capture in it" in line) == (not shown["captures"])


def test_render_false_draws_nothing(tmp_path, monkeypatch, capsys):
    code, out, err, run, summary = _run(tmp_path, monkeypatch, capsys, "render=false")
    assert code == 0 and err == "", err
    for name in FIGURES:
        assert not (run / name).exists(), name
        assert name not in summary["files"]
    assert summary["render"] is None
    assert "figures:" not in out and "held-out lifetimes" in out
    # a resume keeps the run's render=false; render= may be given with it (it changes no result)
    code, out, err = cli(capsys, f"resume={run}")
    assert code == 0 and "already finished" in out, err
    assert not any((run / name).exists() for name in FIGURES)
    code, out, err = cli(capsys, f"resume={run}", "render=true")
    assert code == 0 and "figures: curves.png, capture.mp4" in out, err
    assert all((run / name).is_file() for name in FIGURES)
    assert json.loads((run / "summary.json").read_text())["render"]["video"] == "capture.mp4"


def test_a_rendering_failure_leaves_a_complete_run_and_one_warning(tmp_path, monkeypatch, capsys):
    import cone_mj.analysis.video as video

    def broken(*args, **kwargs):
        raise RuntimeError("no OpenGL here\nsecond line of the traceback")

    monkeypatch.setattr(video, "render_capture", broken)
    code, out, err, run, summary = _run(tmp_path, monkeypatch, capsys)
    assert code == 0, err
    assert err.count("\n") == 1 and err.startswith(
        "cone-mj: warning: capture video not rendered: no OpenGL here"
    )
    assert "the run is complete (render=false skips it)" in err
    assert summary["complete"] and summary["best_fitness"] is not None
    assert summary["test"]["lifetimes"] == 10 and len(summary["test"]["capture_per_lifetime"]) == 10
    assert (run / "best_team.npz").is_file() and (run / "metrics.csv").read_text().count("\n") == 2
    assert (run / "curves.png").is_file()  # each figure on its own
    assert not (run / "capture.mp4").exists() and not (run / "capture.png").exists()
    assert summary["render"]["curves"] == "curves.png" and summary["render"]["video"] is None
    assert "capture.mp4" not in summary["files"] and "curves.png" in summary["files"]
    assert "figures: curves.png in" in out and "run directory:" in out


def test_a_gl_failure_is_told_in_one_line(tmp_path, monkeypatch, capsys):
    import cone_mj.analysis.run_curves as curves
    import cone_mj.analysis.video as video

    def no_gl(*args, **kwargs):
        raise RuntimeError("The OpenGL platform library has not been loaded. This may be due to ...")

    def no_curves(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(video, "render_capture", no_gl)
    monkeypatch.setattr(curves, "run_curves", no_curves)
    code, out, err, run, summary = _run(tmp_path, monkeypatch, capsys)
    assert code == 0 and summary["complete"], err
    lines = err.splitlines()
    assert len(lines) == 2, err
    assert lines[0].startswith("cone-mj: warning: curves.png not drawn: disk full;")
    assert (
        lines[1].startswith(
            "cone-mj: warning: capture video not rendered: rendering failed: mujoco found no OpenGL context"
        )
        and "MUJOCO_GL=egl" in lines[1]
    )
    assert not any((run / name).exists() for name in FIGURES)
    assert "figures:" not in out and np.isfinite(summary["best_fitness"])


def test_the_final_lines_name_the_first_capture():
    summary = {
        "method": "cne",
        "task": "pursuit/team_type_2",
        "protocol": "quick",
        "prey": "evolved",
        "seed": 0,
        "generations_done": 35,
        "generations": 35,
        "evaluations": 10,
        "wall_seconds": 300.0,
        "best_fitness": None,
        "run_dir": "runs/x",
        "test": {
            "lifetimes": 10,
            "fitness": 1.0,
            "capture_fitness": 8.0,
            "capture_fitness_sd": 1.0,
            "lifetimes_with_capture": 4,
            "capture_per_lifetime": [0, 0, 20] + [0] * 7,
        },
        "render": {
            "curves": "curves.png",
            "video": "capture.mp4",
            "png": "capture.png",
            "lifetime": 2,
            "seed": 7,
            "captures": True,
            "first_capture": {"epoch": 1, "iteration": 86},
        },
    }
    line = format_summary(summary).splitlines()[-2]
    assert line == (
        "figures: curves.png, capture.mp4 (held-out lifetime 3 of 10, first capture at epoch 2 "
        "iteration 87), capture.png in runs/x"
    )
    summary["render"] = None
    assert "figures" not in format_summary(summary)
