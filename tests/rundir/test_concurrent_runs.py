"""Fresh runs racing into one new hydra.run.dir: exactly one runs, the others exit with one line and touch
nothing of it (issue 36 case 2: the loser's cleanup removed the holder's directory)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys

from cone_mj import rundir
from tests.experiment.helpers import SMOKE, cli

N = 4
HOLD_LOCK = """
import sys, time
from cone_mj import rundir
with rundir.lock(sys.argv[1]):
    print("locked", flush=True)
    time.sleep(120)
"""


def _tree(path) -> dict:
    """Every file under `path` with its bytes."""
    return {str(p.relative_to(path)): p.read_bytes() for p in sorted(path.rglob("*")) if p.is_file()}


def test_n_fresh_runs_racing_into_one_new_directory_exactly_one_runs(tmp_path):
    target = tmp_path / "new" / "cc4"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    procs = [
        subprocess.Popen(
            [sys.executable, "-m", "cone_mj", *SMOKE, f"seed={5 + i}", f"hydra.run.dir={target}"],
            cwd=tmp_path,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for i in range(N)
    ]
    results = [(p.wait(timeout=300), *p.communicate()) for p in procs]
    winners = [i for i, (code, _, _) in enumerate(results) if code == 0]
    assert len(winners) == 1, [(code, err) for code, _, err in results]
    for i, (code, out, err) in enumerate(results):
        if i in winners:
            continue
        assert code in (1, 2) and err.count("\n") == 1, (code, err)
        assert "in use by another cone-mj process" in err or "never reuses a directory" in err, err
        assert "running" not in out
    seed = 5 + winners[0]
    assert rundir.read_config(target)["seed"] == seed
    # Hydra's files are the winner's
    assert f"seed={seed}" in (target / ".hydra" / "overrides.yaml").read_text()
    summary = json.loads((target / "summary.json").read_text())
    assert summary["complete"] and summary["seed"] == seed


def test_a_fresh_run_into_a_directory_another_process_holds_touches_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    target = tmp_path / "held"
    target.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD_LOCK, str(target)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "locked"
        before = _tree(target)
        code, out, err = cli(capsys, *SMOKE, f"hydra.run.dir={target}")
        assert code == 1 and err.count("\n") == 1, err
        assert f"in use by another cone-mj process (pid {holder.pid})" in err
        # no .hydra/, nothing removed
        assert _tree(target) == before and sorted(os.listdir(target)) == [rundir.LOCK]
    finally:
        os.kill(holder.pid, signal.SIGKILL)
        holder.wait()
