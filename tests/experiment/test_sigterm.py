"""SIGTERM (`kill`, a scheduler's stop) says what Ctrl-C says: the run stops, prints its resume= line and
exits 128 + 15 (issue 20: it used to exit 143 with no message)."""

import os
import signal
import subprocess
import sys
import time


def test_sigterm_prints_the_resume_line_and_exits_143(tmp_path):
    run = tmp_path / "run"
    cmd = [
        sys.executable,
        "-m",
        "cone_mj",
        "protocol=smoke",
        "protocol.generations=200",
        "render=false",
        "workers=0",
        f"hydra.run.dir={run}",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    deadline = time.monotonic() + 120
    while (
        not ((run / "metrics.csv").is_file() and (run / "metrics.csv").stat().st_size)
        and time.monotonic() < deadline
    ):
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.2)
    os.kill(proc.pid, signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM
    assert (
        err.strip().splitlines()[-1] == f"cone-mj: terminated (SIGTERM); continue with: cone-mj resume={run}"
    )
    assert (run / "config.yaml").stat().st_size > 0
