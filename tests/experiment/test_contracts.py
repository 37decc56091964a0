"""Runner contracts: one process per run directory, checkpoints that catch hand edits and full disks,
versions recorded, a bounded pool."""

import os
import shutil
import signal
import subprocess
import sys

import pytest

from .helpers import SMOKE, cli, run

HOLD_LOCK = """
import sys, time
from cone_mj import rundir
with rundir.lock(sys.argv[1]):
    print("locked", flush=True)
    time.sleep(120)
"""


@pytest.fixture(scope="module")
def _finished_template(tmp_path_factory):
    root = tmp_path_factory.mktemp("finished")
    assert run(*SMOKE, "protocol.generations=1", f"hydra.run.dir={root / 'run'}") == 0
    return root / "run"


@pytest.fixture
def finished_run(_finished_template, tmp_path, monkeypatch):
    """A copy of a finished one-generation smoke run, in tmp_path/run."""
    monkeypatch.chdir(tmp_path)
    shutil.copytree(_finished_template, tmp_path / "run")
    return tmp_path / "run"


def test_a_second_process_on_a_run_directory_stops_at_once(finished_run, capsys):
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD_LOCK, str(finished_run)], stdout=subprocess.PIPE, text=True
    )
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
    assert code == 2 and err.count("\n") == 1 and "workers=1000 is not allowed: at most" in err, err
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").iterdir())


def test_a_joblib_sweep_with_worker_processes_completes(tmp_path):
    """docs/scaling.md's n_jobs x workers setup: pool workers spawned inside loky workers."""
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    from .helpers import cli_process

    proc = cli_process(
        tmp_path,
        "-m",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        "protocol=smoke",
        "protocol.generations=1",
        "seed=0,1",
        "workers=1",
    )
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert "cannot find context" not in err and out.count("run directory:") == 2
    (sweep,) = (tmp_path / "runs" / "multirun").iterdir()
    jobs = sorted(p.name for p in sweep.iterdir() if p.is_dir())
    assert jobs == ["0_cone_team2_seed0", "1_cone_team2_seed1"]
    for job in jobs:
        assert (sweep / job / "summary.json").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]  # no stray .hydra or log


@pytest.mark.parametrize("edit", ["rng", "gst", "elapsed"])
def test_a_hand_edited_checkpoint_is_refused(finished_run, capsys, edit):
    import json

    path = finished_run / "checkpoint" / "state.json"
    doc = json.loads(path.read_text())
    if edit == "rng":
        doc["state"]["rng"] = doc["state"]["rng"].replace("1", "2", 1)
    elif edit == "gst":
        doc["state"]["gst"] += 0.01
    else:
        doc["runner"]["elapsed"] += 1.0
    path.write_text(json.dumps(doc, indent=1))
    before = {p.name: p.read_bytes() for p in finished_run.rglob("*") if p.is_file()}
    code, _, err = cli(capsys, f"resume={finished_run}")
    assert code == 2 and err.count("\n") == 1 and "was edited or damaged" in err, err
    assert {p.name: p.read_bytes() for p in finished_run.rglob("*") if p.is_file()} == before


class _FullDisk:
    """open() that fails with ENOSPC on the n-th binary write (of a file whose name holds `only`, if given)
    after writing half, like a disk filling up."""

    def __init__(self, n: int, only: str = ""):
        self.n, self.calls, self.only = n, 0, only

    def __call__(self, path, mode="r", *args, **kwargs):
        import builtins
        import errno

        f = builtins.open(path, mode, *args, **kwargs)
        if "w" in mode and "b" in mode and self.only in str(path):
            self.calls += 1
            if self.calls == self.n:

                def write(data, _write=f.write):
                    _write(data[: len(data) // 2])
                    raise OSError(errno.ENOSPC, "No space left on device", str(path))

                f.write = write
        return f


def test_a_full_disk_keeps_the_previous_checkpoint_and_leaves_no_partial_file(tmp_path, monkeypatch):
    import numpy as np

    from cone_mj.rundir import checkpoint, files

    checkpoint.save(tmp_path, {"genomes": np.arange(4.0), "generation": 1}, {"generation": 1})
    before = sorted((p.name, p.read_bytes()) for p in tmp_path.iterdir())
    for n in (1, 2):  # the arrays, then state.json
        full = _FullDisk(n)
        # every file of a run is written by files.atomic_write
        monkeypatch.setattr(files, "open", full, raising=False)
        with pytest.raises(OSError, match="No space left"):
            checkpoint.save(tmp_path, {"genomes": np.arange(4.0) + 1, "generation": 2}, {"generation": 2})
        assert sorted((p.name, p.read_bytes()) for p in tmp_path.iterdir()) == before
    monkeypatch.undo()
    state, runner = checkpoint.load(tmp_path)
    assert runner["generation"] == 1 and list(state["genomes"]) == [0, 1, 2, 3]


def test_a_run_on_a_full_disk_stops_with_one_line_and_resumes(tmp_path, monkeypatch, capsys):
    from cone_mj.rundir import files

    monkeypatch.chdir(tmp_path)
    # generation 1's arrays
    monkeypatch.setattr(files, "open", _FullDisk(2, only="state.next.npz"), raising=False)
    code, _, err = cli(capsys, *SMOKE, "protocol.generations=2", "hydra.run.dir=run")
    assert (
        code == 1
        and err.count("\n") == 1
        and "No space left on device" in err
        and f"resume={tmp_path / 'run'}" in err
    ), err
    assert not (tmp_path / "run" / "checkpoint" / "state.next.npz").exists()
    monkeypatch.undo()
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "resume=run")
    assert code == 0, err
    rows = (tmp_path / "run" / "metrics.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 and [r.split(",")[0] for r in rows[1:]] == ["0", "1"]


def test_a_run_records_its_versions_and_a_resume_under_other_physics_is_refused_unless_allowed(
    finished_run, capsys
):
    import json
    import platform

    import mujoco
    import numpy as np

    path = finished_run / "versions.json"
    recorded = json.loads(path.read_text())
    assert recorded["python"] == platform.python_version()
    assert recorded["mujoco"] == mujoco.__version__ and recorded["numpy"] == np.__version__
    assert recorded["cone_mj"] and recorded["dm_control"]
    import subprocess
    from pathlib import Path

    import cone_mj

    head = subprocess.run(
        ["git", "-C", str(Path(cone_mj.__file__).parent), "rev-parse", "HEAD"], capture_output=True, text=True
    )
    if head.returncode == 0:  # a git checkout (CI clones one): the commit that made the run, maybe "-dirty"
        assert recorded["cone_mj_commit"].removesuffix("-dirty") == head.stdout.strip()
    else:
        assert recorded["cone_mj_commit"] is None
    summary = json.loads((finished_run / "summary.json").read_text())
    assert summary["versions"] == recorded
    code, _, err = cli(capsys, f"resume={finished_run}")
    assert code == 0 and "warning" not in err
    path.write_text(json.dumps({**recorded, "mujoco": "3.1.0"}))  # physics changed: refused unless allowed
    code, out, err = cli(capsys, f"resume={finished_run}")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"mujoco 3.1.0 -> {mujoco.__version__}" in err and "allow_version_change=true" in err
    code, out, err = cli(capsys, f"resume={finished_run}", "allow_version_change=yes")
    assert code == 2 and "allow_version_change=yes is not allowed" in err and err.count("\n") == 1
    code, out, err = cli(capsys, f"resume={finished_run}", "allow_version_change=true")
    assert code == 0 and "already finished" in out
    assert err.count("\n") == 1 and f"mujoco 3.1.0 -> {mujoco.__version__}" in err and "may differ" in err
    path.write_text(json.dumps({**recorded, "hydra-core": "1.3.0"}))  # not numeric: a warning only
    code, out, err = cli(capsys, f"resume={finished_run}")
    assert code == 0 and err.count("\n") == 1 and "hydra-core 1.3.0 ->" in err and "may differ" in err
    path.write_text(json.dumps({k: v for k, v in recorded.items() if k != "cone_mj_commit"}))  # an older run
    code, _, err = cli(capsys, f"resume={finished_run}")
    assert code == 0 and "warning" not in err


def test_a_run_records_its_cpu_and_numpy_kernels_and_a_resume_on_other_kernels_warns(finished_run, capsys):
    """numpy picks SIMD kernels by CPU and some reach results (docs/reproducibility.md): versions.json names
    the CPU and numpy's dispatch groups, a resume where numpy dispatches others warns (not refused: the same
    versions), and the report flags runs made on other kernels."""
    import json

    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    path = finished_run / "versions.json"
    recorded = json.loads(path.read_text())
    assert recorded["numpy_simd"] == " ".join(f for f in __cpu_dispatch__ if __cpu_features__.get(f))
    assert recorded["cpu"] and isinstance(recorded["cpu"], str)
    other = "X86_V3" if recorded["numpy_simd"] == "X86_V3 X86_V4 AVX512_ICL" else "X86_V3 X86_V4 AVX512_ICL"
    # other than this host's
    path.write_text(json.dumps({**recorded, "numpy_simd": other, "cpu": "Other CPU"}))
    code, _, err = cli(capsys, f"resume={finished_run}")
    assert code == 0 and err.count("\n") == 1 and f"numpy_simd {other} ->" in err, err
    assert "cpu Other CPU ->" in err and "may differ" in err
    path.write_text(json.dumps(recorded))


def test_the_report_flags_runs_made_on_other_numpy_kernels():
    import pandas as pd

    from cone_mj.analysis.drift import drift_lines

    runs = pd.DataFrame(
        {"run": ["a", "b", "c"], "versions_numpy_simd": ["X86_V3", "X86_V3", "X86_V3 X86_V4"]}
    )
    text = "".join(drift_lines(runs))
    assert "- numpy_simd: X86_V3: 2 runs (`a`, `b`); X86_V3 X86_V4: 1 run (`c`)" in text, text
    assert drift_lines(runs.iloc[:2]) == []
