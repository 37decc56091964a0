"""Runner contracts: one process per run directory, checkpoints that catch hand edits and full disks,
versions recorded, a bounded pool."""

import os
import signal
import subprocess
import sys

import pytest

from .helpers import SMOKE, cli

HOLD_LOCK = """
import sys, time
from cone_mj.experiment import rundir
with rundir.lock(sys.argv[1]):
    print("locked", flush=True)
    time.sleep(120)
"""


@pytest.fixture
def finished_run(tmp_path, monkeypatch, capsys):
    """A finished one-generation smoke run in tmp_path/run."""
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, *SMOKE, "protocol.generations=1", "hydra.run.dir=run")
    assert code == 0, err
    return tmp_path / "run"


def test_a_second_process_on_a_run_directory_stops_at_once(finished_run, capsys):
    holder = subprocess.Popen([sys.executable, "-c", HOLD_LOCK, str(finished_run)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        before = (finished_run / "metrics.csv").read_bytes()
        code, out, err = cli(capsys, f"resume={finished_run}")
        assert code == 1 and err.count("\n") == 1, err
        assert f"in use by another cone-mj process (pid {holder.pid})" in err
        assert (finished_run / "metrics.csv").read_bytes() == before
    finally:
        os.kill(holder.pid, signal.SIGKILL)
        holder.wait()
    code, out, err = cli(capsys, f"resume={finished_run}")  # the kernel freed the lock of the killed holder
    assert code == 0 and "already finished" in out, err


@pytest.mark.parametrize("kind", ["nan", "truncated", "text"])
def test_a_bad_prey_file_stops_the_cli_before_anything_is_written(tmp_path, monkeypatch, capsys, kind):
    from tests.world.test_prey_files import bad_prey_files

    monkeypatch.chdir(tmp_path)
    path = bad_prey_files(tmp_path)[kind]
    code, _, err = cli(capsys, *SMOKE, f"prey.file={path}")
    assert code == 2 and err.count("\n") == 1 and str(path) in err, err
    assert "pickled" not in err and not (tmp_path / "runs").exists()


def test_workers_beyond_the_cap_stop_with_one_line_and_no_run_directory(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, "protocol=smoke", "workers=1000")
    assert code in (1, 2) and err.count("\n") == 1 and "workers=1000 is not allowed: at most" in err, err
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").iterdir())


def test_a_joblib_sweep_with_worker_processes_completes(tmp_path):
    """docs/scaling.md's n_jobs x workers setup: pool workers spawned inside loky workers."""
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    from .helpers import cli_process

    proc = cli_process(tmp_path, "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "protocol=smoke",
                       "protocol.generations=1", "seed=0,1", "workers=1")
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert "cannot find context" not in err and out.count("run directory:") == 2
    (sweep,) = (tmp_path / "runs" / "multirun").iterdir()
    jobs = sorted(p.name for p in sweep.iterdir() if p.is_dir())
    assert jobs == ["0_cone_team2_seed0", "1_cone_team2_seed1"]
    for job in jobs:
        assert (sweep / job / "summary.json").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]  # no stray .hydra or log
