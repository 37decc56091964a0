"""make run's first run: CONE and CNE in one sweep directory, the report with the baselines, a few terminal
lines, and the fittest team filmed; without a GL backend the video is one warning line and the rest
completes."""

import os
import subprocess
import sys

import pandas as pd

from cone_mj.campaign import first_run

SMOKE = ["--protocol", "smoke", "workers=0", "protocol.generations=2", "protocol.iterations=20"]


def test_the_first_run_compares_cone_and_cne_with_the_baselines(tmp_path, capsys):
    sweep = tmp_path / "first"
    assert first_run.main(["--out", str(sweep), *SMOKE]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[-1] == f"sweep directory: {sweep}"
    assert "job 1 of 2: cone" in out and "job 2 of 2: cne" in out
    runs = pd.read_csv(sweep / "report" / "runs.csv")
    assert sorted(runs["method"]) == ["cne", "cone"]
    for method in ("cone", "cne", "heuristic", "random"):
        assert any(line.strip().startswith(method) and "captures in" in line for line in out.splitlines()), (
            method
        )
    assert (sweep / "report" / "figures" / "curves_team2.png").is_file()
    assert (sweep / "capture.mp4").stat().st_size > 0 and (sweep / "capture.png").read_bytes()[
        :4
    ] == b"\x89PNG"
    assert "capture.mp4, capture.png: " in out


def test_without_a_gl_backend_the_video_is_one_warning_and_the_rest_completes(tmp_path):
    env = {**os.environ, "MUJOCO_GL": "osmesa", "PYOPENGL_PLATFORM": "osmesa"}  # no OSMesa on these machines
    probe = subprocess.run(
        [sys.executable, "-c", "import ctypes.util; print(ctypes.util.find_library('OSMesa'))"],
        capture_output=True,
        text=True,
    )
    if probe.stdout.strip() != "None":
        env["MUJOCO_GL"] = "disable"  # OSMesa is installed here: turn rendering off instead
    sweep = tmp_path / "first"
    res = subprocess.run(
        [sys.executable, "-m", "cone_mj.campaign.first_run", "--out", str(sweep), *SMOKE],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    warnings = [x for x in res.stderr.splitlines() if "capture video not rendered" in x]
    assert len(warnings) == 1 and "warning" in warnings[0]
    assert (sweep / "report" / "report.md").is_file() and not (sweep / "capture.mp4").exists()
    assert res.stdout.splitlines()[-1] == f"sweep directory: {sweep}"
