"""Smoke runs write every file; kill-and-resume equals an uninterrupted run; damaged checkpoints; sweeps."""

import json
import shutil
import signal
import time

import numpy as np
import pytest
import yaml

from cone_mj.core.progress import Progress
from cone_mj.rundir import checkpoint
from cone_mj.rundir.metrics import MetricsFile, header

from .helpers import SMOKE, cli, cli_process, metrics_without_wall_time, run_dirs, same_results


def test_a_smoke_run_writes_every_file(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *SMOKE, "protocol.generations=2", "seed=5")
    assert code == 0, err
    (run,) = run_dirs(tmp_path)
    assert run.name.endswith("_cone_team2_smoke_seed5")
    assert f"run directory: {run}" in out and "best fitness" in out
    assert err == ""  # no progress bar off a terminal
    for name in (
        "config.yaml",
        "metrics.csv",
        "best_team.npz",
        "summary.json",
        "checkpoint/state.npz",
        "checkpoint/state.json",
        ".hydra/config.yaml",
    ):
        assert (run / name).is_file(), name
    config = yaml.safe_load((run / "config.yaml").read_text())
    assert config["method"]["name"] == "cone" and config["seed"] == 5 and config["eval"]["workers"] == 0
    rows = metrics_without_wall_time(run)
    assert [r["generation"] for r in rows] == ["0", "1"]
    assert {
        "best_fitness",
        "mean_fitness",
        "pop0_S",
        "pop2_label",
        "gst",
        "sst",
        "n_between_recombinations",
        "evaluations",
        "run_best_fitness",
        "max_capture_fitness",
        "mean_capture_fitness",
    } <= set(rows[0])
    with np.load(run / "best_team.npz", allow_pickle=False) as f:
        assert f["team"].shape == (3, 144) and str(f["method"]) == "cone"
    summary = json.loads((run / "summary.json").read_text())
    assert summary["complete"] and summary["generations_done"] == 2 and summary["evaluations"] == 2 * 73
    assert summary["best_fitness"] == float(f_best(run))
    assert summary["prey"] == "evolved" and summary["approach_weight"] == 0.0
    test = summary["test"]  # the best team on held-out lifetimes
    assert test["lifetimes"] == 10 and 0 <= test["lifetimes_with_capture"] <= 10
    assert test["capture_fitness"] == test["fitness"]  # smoke: the paper's fitness alone
    assert "held-out lifetimes" in out
    state = json.loads((run / "checkpoint" / "state.json").read_text())
    assert state["runner"]["generation"] == 2 and "rng" in state["state"]


def f_best(run):
    with np.load(run / "best_team.npz", allow_pickle=False) as f:
        return f["fitness"]


def _wait_for_checkpoint(path, generation, proc, timeout=120.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        try:
            if json.loads(path.read_text())["runner"]["generation"] >= generation:
                return
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.02)
    raise AssertionError("the run did not reach its checkpoint in time")


def test_a_run_killed_mid_generation_and_resumed_equals_an_uninterrupted_run(tmp_path, capsys):
    args = [*SMOKE, "protocol.generations=4", "seed=3"]
    full = tmp_path / "full"
    proc = cli_process(tmp_path, *args, f"hydra.run.dir={full}")
    assert proc.wait(timeout=300) == 0, proc.communicate()

    killed = tmp_path / "killed"
    proc = cli_process(tmp_path, *args, f"hydra.run.dir={killed}")
    _wait_for_checkpoint(killed / "checkpoint" / "state.json", 2, proc)
    time.sleep(0.3)  # well inside generation 2 (a generation takes about a second)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert not (killed / "summary.json").exists()
    assert len(metrics_without_wall_time(killed)) in (2, 3)

    code, out, err = cli(capsys, f"resume={killed}", "workers=1")  # the worker count does not change results
    assert code == 0, err
    assert "resuming cone" in out and "workers=1" in out and f"run directory: {killed}" in out
    same_results(full, killed)
    summary = json.loads((killed / "summary.json").read_text())
    assert summary["complete"] and summary["segments"] == 2
    # resuming a finished run changes nothing
    before = (killed / "metrics.csv").read_text()
    code, out, _ = cli(capsys, f"resume={killed}")
    assert code == 0 and "already finished" in out
    assert (killed / "metrics.csv").read_text() == before


def test_damaged_or_foreign_checkpoints_give_one_line_and_touch_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli(capsys, *SMOKE, "protocol.generations=1", "hydra.run.dir=a", "seed=1")[0] == 0
    assert cli(capsys, *SMOKE, "protocol.generations=1", "hydra.run.dir=b", "seed=2")[0] == 0
    a, b = tmp_path / "a", tmp_path / "b"

    def files(d):
        return {p.relative_to(d): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}

    # foreign: b's checkpoint copied into a
    shutil.rmtree(a / "checkpoint")
    shutil.copytree(b / "checkpoint", a / "checkpoint")
    before = files(a)
    code, _, err = cli(capsys, "resume=a")
    assert code == 2 and err.count("\n") == 1 and "belongs to another run" in err and "seed" in err
    assert files(a) == before

    # damaged: a flipped byte in the arrays
    data = bytearray((b / "checkpoint" / "state.npz").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (b / "checkpoint" / "state.npz").write_bytes(bytes(data))
    before = files(b)
    code, _, err = cli(capsys, "resume=b")
    assert code == 2 and err.count("\n") == 1 and "is damaged" in err
    assert files(b) == before

    # not a checkpoint at all
    (b / "checkpoint" / "state.json").write_text('{"hello": 1}')
    code, _, err = cli(capsys, "resume=b")
    assert code == 2 and "not a cone_mj checkpoint" in err

    # resume keeps the run's own config
    code, _, err = cli(capsys, "resume=a", "seed=4")
    assert code == 2 and "seed=4 is not allowed with resume=" in err


def test_a_kill_between_commit_and_rename_still_loads(tmp_path):
    state = {"genomes": np.arange(6.0), "rng": '{"x": 1}', "generation": 3}
    checkpoint.save(tmp_path, state, {"generation": 3})
    state2 = {"genomes": np.arange(6.0) + 1, "rng": '{"x": 2}', "generation": 4}
    checkpoint.save(tmp_path, state2, {"generation": 4})
    # re-create the moment after the commit of generation 4, before the rename
    (tmp_path / "state.npz").rename(tmp_path / "state.next.npz")
    checkpoint.save.__globals__["np"].savez(tmp_path / "state.npz", genomes=np.zeros(6))  # stale arrays
    loaded, runner = checkpoint.load(tmp_path)
    assert runner["generation"] == 4 and np.array_equal(loaded["genomes"], state2["genomes"])
    assert not (tmp_path / "state.next.npz").exists()


def test_metrics_recover_a_missing_last_row_and_a_half_written_line(tmp_path):
    path = tmp_path / "metrics.csv"
    cols = ["generation", "best_fitness"]
    path.write_text(header(cols) + "0,1.0\n1,2.")  # killed while writing row 1
    m = MetricsFile.reopen(path, cols, rows=2, last_row="1,2.5\n")
    assert path.read_text() == header(cols) + "0,1.0\n1,2.5\n" and m.rows == 2


def test_a_two_job_multirun_completes(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "-m", "method=cone,mesp", *SMOKE, "protocol.generations=1")
    assert code == 0, err
    (sweep,) = (tmp_path / "runs" / "multirun").iterdir()
    jobs = sorted(p for p in sweep.iterdir() if p.is_dir())
    assert [j.name for j in jobs] == ["0_cone_team2_seed0", "1_mesp_team2_seed0"]
    for job in jobs:
        assert json.loads((job / "summary.json").read_text())["complete"]
    assert out.count("run directory:") == 2


class _Tty:
    def __init__(self):
        self.text = ""

    def isatty(self):
        return True

    def write(self, s):
        self.text += s

    def flush(self):
        pass


class _Pipe(_Tty):
    def isatty(self):
        return False


def test_the_progress_bar_shows_on_a_terminal_only():
    tty, pipe = _Tty(), _Pipe()
    for stream in (tty, pipe):
        bar = Progress(10, 0, stream=stream)
        bar.update(4, 12.5, 33.0)
        bar.close()
    assert (
        "gen 4/10" in tty.text and "best 12.5" in tty.text and "33.0 eval/s" in tty.text and "ETA" in tty.text
    )
    assert pipe.text == ""


def test_the_approach_term_shapes_fitness_but_capture_fitness_stays_the_papers(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *SMOKE, "protocol.generations=1", "protocol.approach_weight=0.1")
    assert code == 0, err
    (run,) = run_dirs(tmp_path)
    summary = json.loads((run / "summary.json").read_text())
    assert summary["approach_weight"] == 0.1 and "approach weight 0.1" in out
    row = metrics_without_wall_time(run)[0]
    assert float(row["mean_fitness"]) > float(row["mean_capture_fitness"])  # closeness adds to the fitness
    assert summary["test"]["fitness"] > summary["test"]["capture_fitness"]


@pytest.mark.parametrize("sweep", [[], ["-m", "seed=0,1"]], ids=["run", "multirun"])
def test_a_backend_that_cannot_start_gives_one_line_exit_1_and_no_run_directory(
    sweep, tmp_path, monkeypatch, capsys
):
    from cone_mj.experiment import run

    def unreachable(plan):
        raise ConnectionError(
            "Could not find any running Ray instance.\nPlease specify the one to connect to."
        )

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(run, "make_pool", unreachable)
    code, out, err = cli(capsys, *sweep, *SMOKE)
    assert code == 1
    assert err == (
        "cone-mj: error: eval=local: the evaluation backend did not start: Could not find any running "
        "Ray instance.; Please specify the one to connect to.\n"
    )
    assert list(tmp_path.iterdir()) == []  # not even an empty runs/


def test_a_worker_failing_mid_run_gives_one_line_and_the_run_resumes(tmp_path, monkeypatch, capsys):
    from cone_mj.experiment import run

    real = run.make_pool

    class Failing:
        """The real pool, until its fourth batch (generation 1: CONE asks genotypes, elites, validation)."""

        def __init__(self, plan):
            self.pool, self.calls = real(plan), 0
            self.n_predators, self.n_epochs = self.pool.n_predators, self.pool.n_epochs

        def __getattr__(self, name):
            return getattr(self.pool, name)

        def evaluate(self, *args, **kwargs):
            self.calls += 1
            if self.calls == 4:
                raise RuntimeError(
                    "evaluation worker 1 died (exit code -9) while evaluating teams 0-9\nMemoryError"
                )
            return self.pool.evaluate(*args, **kwargs)

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(run, "make_pool", Failing)
    code, out, err = cli(capsys, *SMOKE, "protocol.generations=3")
    (path,) = run_dirs(tmp_path)
    assert code == 1 and err.count("\n") == 1, err
    assert err.startswith(
        "cone-mj: error: evaluation worker 1 died (exit code -9) while evaluating teams 0-9; "
        "MemoryError; the run stopped with 1 of 3 generations done"
    )
    assert f"resume={path}" in err
    assert len(metrics_without_wall_time(path)) == 1
    monkeypatch.setattr(run, "make_pool", real)
    code, out, err = cli(capsys, f"resume={path}")
    assert code == 0, err
    assert json.loads((path / "summary.json").read_text())["generations_done"] == 3


def test_a_worker_traceback_is_cut_to_its_summary_line():
    from cone_mj.core.checks import error_line as _one_line

    tb = (
        'Traceback (most recent call last):\n  File "w.py", line 3, in run\n    raise '
        'ValueError("bad")\nValueError: bad'
    )
    pool_style = RuntimeError(
        f"evaluation worker 0 raised while evaluating teams 0-9 of generation 1: ValueError: bad\n{tb}"
    )
    assert (
        _one_line(pool_style)
        == "evaluation worker 0 raised while evaluating teams 0-9 of generation 1: ValueError: bad"
    )
    assert _one_line(RuntimeError("")) == "RuntimeError"


def test_every_methods_best_team_is_chosen_by_its_validation_score(tmp_path, monkeypatch, capsys):
    """summary.json's best fitness is the best team's score on the validation lifetimes (re-evaluated here);
    every method spends the same evaluations per generation, printed in the first line."""
    from cone_mj.core.seeds import validation_seeds
    from cone_mj.experiment.plan import plan
    from cone_mj.rundir import read_config

    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "-m", *SMOKE, "protocol.generations=2", "method=cne,ccga,mesp,cone")
    assert code == 0, err
    runs = sorted(p for p in (tmp_path / "runs" / "multirun").glob("*/*") if (p / "summary.json").is_file())
    assert len(runs) == 4
    budgets = []
    for run in runs:
        summary = json.loads((run / "summary.json").read_text())
        p = plan(read_config(run))
        lifetimes = p.make_method().params.validation_lifetimes
        team = np.load(run / "best_team.npz", allow_pickle=False)["team"]
        seeds = validation_seeds(p.seed, lifetimes)
        result = p.factory().evaluate(np.repeat(team[None], len(seeds), axis=0), seeds)
        assert summary["best_fitness"] == pytest.approx(float(np.mean(result.team_fitness)), abs=1e-12), (
            run.name
        )
        assert f"{summary['evaluations_per_generation']} evaluations per generation" in out
        budgets.append(summary["evaluations_per_generation"])
    assert max(budgets) <= 1.02 * min(budgets), budgets
