"""logger=tensorboard / mlflow / wandb mirror a run (SPEC §12): read back with their own readers,
continued by resume= without a step twice, and a logger that fails is one warning line while the run
completes."""

from __future__ import annotations

import re
import socket
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from cone_mj.experiment.cli import validate
from cone_mj.experiment.errors import UsageError
from cone_mj.experiment.loggers import hub, values
from cone_mj.experiment.loggers.tensorboard import TensorBoardLogger
from cone_mj.experiment.run import run_experiment
from cone_mj.rundir import metrics

from .helpers import SMOKE, cli

RUN = [*SMOKE, "protocol.generations=3", "protocol.iterations=10", "protocol.n_epochs=1", "seed=5"]


def scalars_of(run_dir) -> dict:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir / "tensorboard"), size_guidance={"scalars": 0})
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


def numeric_rows(run_dir) -> list[dict]:
    return [values.scalars(r) for r in metrics.read(run_dir / "metrics.csv")]


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    """One sqlite MLflow store for the module (creating its tables takes seconds)."""
    return f"sqlite:///{tmp_path_factory.mktemp('mlflow') / 'mlflow.db'}"


def mlflow_runs(uri, experiment):
    import mlflow

    mlflow.set_tracking_uri(uri)
    return mlflow.search_runs(experiment_names=[experiment])


def test_tensorboard_holds_every_metric_at_every_generation(tmp_path):
    run = tmp_path / "run"
    summary = run_experiment(validate([*RUN, "logger=tensorboard"])[1], run)
    got, rows = scalars_of(run), numeric_rows(run)
    assert len(rows) == 3
    for column in rows[0]:
        assert [s for s, _ in got[column]] == [0, 1, 2], column
        # simple_value: float32
        assert [v for _, v in got[column]] == [np.float32(r[column]) for r in rows], column
    assert got["test/fitness"] == [(3, np.float32(summary["test"]["fitness"]))]


def test_mlflow_run_has_params_metric_history_and_artifacts(tmp_path, store):
    from mlflow.tracking import MlflowClient

    run = tmp_path / "run"
    summary = run_experiment(
        validate([*RUN, "logger=mlflow", f"logger.tracking_uri={store}", "logger.experiment=one"])[1], run
    )
    df = mlflow_runs(store, "one")
    assert len(df) == 1 and df["status"][0] == "FINISHED" and df["tags.mlflow.runName"][0] == "run"
    assert df["params.method.name"][0] == "cone" and df["params.seed"][0] == "5"
    assert df["params.protocol.iterations"][0] == "10"
    client, run_id = MlflowClient(store), df["run_id"][0]
    rows = numeric_rows(run)
    for column in rows[0]:
        assert [(m.step, m.value) for m in client.get_metric_history(run_id, column)] == [
            (g, r[column]) for g, r in enumerate(rows)
        ], column
    assert df["metrics.test/capture_fitness"][0] == summary["test"]["capture_fitness"]
    assert [a.path for a in client.list_artifacts(run_id)] == ["best_team.npz"]  # render=false: no figures
    assert df["artifact_uri"][0].startswith(
        (Path(store.removeprefix("sqlite:///")).parent / "artifacts").as_uri()
    )


def test_resume_continues_the_same_logged_run_without_a_step_twice(tmp_path, store, monkeypatch):
    """Stopped after generation 1's row was committed but before any logger had it: resume= logs 1 and 2
    once."""
    from mlflow.tracking import MlflowClient

    run, args = (
        tmp_path / "run",
        [*RUN, "logger=[tensorboard,mlflow]", f"logger.tracking_uri={store}", "logger.experiment=resumed"],
    )
    real = hub.Loggers.generation

    def stop_at_1(self, flat):
        if flat["generation"] == 1:
            raise KeyboardInterrupt
        real(self, flat)

    monkeypatch.setattr(hub.Loggers, "generation", stop_at_1)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(validate(args)[1], run)
    assert len(metrics.read(run / "metrics.csv")) == 2
    first = mlflow_runs(store, "resumed")
    assert list(first["status"]) == ["KILLED"]
    monkeypatch.setattr(hub.Loggers, "generation", real)
    run_experiment(validate(args)[1], run, resume=True)
    df = mlflow_runs(store, "resumed")
    assert list(df["run_id"]) == list(first["run_id"]) and list(df["status"]) == ["FINISHED"]
    history = MlflowClient(store).get_metric_history(df["run_id"][0], "best_fitness")
    assert [m.step for m in history] == [0, 1, 2]
    assert [s for s, _ in scalars_of(run)["best_fitness"]] == [0, 1, 2]
    assert len(list((run / "tensorboard").glob("events.out.tfevents.*"))) == 2  # one file per segment


def test_a_logger_that_raises_mid_run_is_one_warning_and_the_run_completes(tmp_path, capsys, monkeypatch):
    real = TensorBoardLogger.log

    def full_disk(self, step, values):
        if step == 1:
            raise OSError(28, "No space left on device")
        real(self, step, values)

    monkeypatch.setattr(TensorBoardLogger, "log", full_disk)
    run = tmp_path / "run"
    capsys.readouterr()
    summary = run_experiment(validate([*RUN, "logger=tensorboard"])[1], run)
    err = capsys.readouterr().err.strip().splitlines()
    assert summary["complete"] and len(metrics.read(run / "metrics.csv")) == 3
    assert len(err) == 1 and err[0].startswith("cone-mj: warning: logger=tensorboard failed (generation): ")
    assert "No space left on device" in err[0] and "metrics.csv stays complete" in err[0]
    assert [s for s, _ in scalars_of(run)["best_fitness"]] == [0]


def test_unreachable_tracking_server_is_one_line_at_start_and_the_others_go_on(tmp_path, capsys):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    run = tmp_path / "run"
    capsys.readouterr()
    summary = run_experiment(
        validate([*RUN, "logger=[mlflow,tensorboard]", f"logger.tracking_uri=http://127.0.0.1:{port}"])[1],
        run,
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert summary["complete"]
    assert err == [
        f"cone-mj: warning: logger=mlflow did not start: no tracking server answers at "
        f"logger.tracking_uri=http://127.0.0.1:{port}: Connection refused; the run goes on without it"
    ]
    assert [s for s, _ in scalars_of(run)["best_fitness"]] == [0, 1, 2]


def test_a_missing_package_is_one_line_with_the_install_command(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "wandb", None)  # import wandb raises ImportError (name='wandb')
    capsys.readouterr()
    run_experiment(validate([*RUN, "protocol.generations=1", "logger=wandb"])[1], tmp_path / "run")
    assert capsys.readouterr().err.strip().splitlines() == [
        "cone-mj: warning: logger=wandb needs wandb: pip install 'cone_mj[wandb]'; the run goes on without it"
    ]


class FakeWandb(types.ModuleType):
    """wandb is not installed here: its calls recorded (init's arguments, logged steps, artifacts, finish)."""

    def __init__(self):
        super().__init__("wandb")
        self.inits, self.logged, self.artifacts, self.finished = [], [], [], []
        fake = self

        class Run:
            summary: dict = {}

            def log(self, data, step):
                fake.logged.append(step)

            def log_artifact(self, artifact):
                fake.artifacts.append(sorted(artifact.files))

            def finish(self, exit_code=0):
                fake.finished.append(exit_code)

        class Artifact:
            def __init__(self, name, type):
                self.files = []

            def add_file(self, path):
                self.files.append(path.rsplit("/", 1)[-1])

        self.Run, self.Artifact = Run, Artifact

    def init(self, **kwargs):
        self.inits.append(kwargs)
        return self.Run()


def stopped_then_resumed(args, run, monkeypatch) -> dict:
    """Run `args` into `run`, stopped (KeyboardInterrupt) at generation 1 once the loggers got its row, then
    resume it; the resumed run's summary."""
    real = hub.Loggers.generation

    def stop_at_1(self, flat):
        real(self, flat)
        if flat["generation"] == 1:
            raise KeyboardInterrupt

    monkeypatch.setattr(hub.Loggers, "generation", stop_at_1)
    with pytest.raises(KeyboardInterrupt):
        run_experiment(validate(args)[1], run)
    monkeypatch.setattr(hub.Loggers, "generation", real)
    return run_experiment(validate(args)[1], run, resume=True)


def test_wandb_is_offline_and_resume_continues_its_run_id(tmp_path, monkeypatch):
    fake = FakeWandb()
    monkeypatch.setitem(sys.modules, "wandb", fake)
    run = tmp_path / "run"
    stopped_then_resumed([*RUN, "logger=wandb"], run, monkeypatch)
    first, second = fake.inits
    assert first["mode"] == "offline" and first["resume"] == "allow" and first["dir"] == str(run)
    assert first["config"]["method.name"] == "cone" and second["config"] is None
    assert second["id"] == first["id"]
    assert fake.logged == [0, 1, 2] and fake.finished == [1, 0] and fake.artifacts == [["best_team.npz"]]


def test_a_sweep_is_one_mlflow_experiment_with_a_run_per_job(tmp_path, capsys, store, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(
        capsys,
        "-m",
        *RUN,
        "seed=1,2",
        "logger=mlflow",
        f"logger.tracking_uri={store}",
        "hydra.sweep.dir=runs/multirun/s",
    )
    assert code == 0, err
    df = mlflow_runs(store, "runs/multirun/s")
    assert sorted(df["params.seed"]) == ["1", "2"] and set(df["status"]) == {"FINISHED"}


def test_the_default_store_is_runs_mlflow_beside_the_runs(tmp_path):
    from cone_mj.experiment.loggers.mlflow import default_store

    assert default_store(tmp_path / "runs" / "multirun" / "t" / "0_job") == tmp_path / "runs" / "mlflow"
    assert default_store(tmp_path / "x" / "run") == tmp_path / "x" / "mlflow"


@pytest.mark.parametrize("override", ["logger=foo", "logger=[tensorboard,foo]"])
def test_an_unknown_logger_is_one_line_listing_them(override):
    with pytest.raises(
        UsageError, match=r"^logger=foo is not allowed: choose one of csv, tensorboard, mlflow, wandb$"
    ):
        validate([override])


def test_logger_csv_is_the_run_directory_alone(tmp_path):
    run = tmp_path / "run"
    run_experiment(validate([*RUN, "protocol.generations=1"])[1], run)
    assert not (run / "loggers.json").exists() and not (run / "tensorboard").exists()


def test_wandb_offline_for_real(tmp_path, monkeypatch):
    """The installed wandb, offline: the run's files under <run>/wandb/ with the id of loggers.json, and
    resume= opens the same id again (W&B's offline files have no Python reader: the stand-in above checks the
    steps)."""
    pytest.importorskip("wandb")
    import json

    for key in ("WANDB_MODE", "WANDB_API_KEY", "WANDB_DIR"):
        monkeypatch.delenv(key, raising=False)
    run = tmp_path / "run"
    summary = stopped_then_resumed([*RUN, "logger=wandb"], run, monkeypatch)
    state = json.loads((run / "loggers.json").read_text())["wandb"]
    assert summary["complete"] and state["step"] == 2 and state["finished"] is True
    runs = sorted((run / "wandb").glob("offline-run-*"))
    # one directory per segment, named to the second; W&B appends -1, -2 when two segments start in the same
    # second
    named = re.compile(rf"offline-run-\d{{8}}_\d{{6}}-{re.escape(state['id'])}(-\d+)?")
    assert runs and all(named.fullmatch(r.name) for r in runs), [r.name for r in runs]
    assert all((r / f"run-{state['id']}.wandb").is_file() for r in runs)


def test_a_logger_given_with_resume_gets_the_rows_so_far(tmp_path, capsys):
    """`cone-mj resume=<finished csv run> logger=tensorboard`: every generation and the test, once each."""
    run = tmp_path / "run"
    run_experiment(validate(RUN)[1], run)
    code, _, err = cli(capsys, f"resume={run}", "logger=tensorboard")
    assert code == 0, err
    got, rows = scalars_of(run), numeric_rows(run)
    assert all([s for s, _ in got[column]] == [0, 1, 2] for column in rows[0])
    assert [s for s, _ in got["test/fitness"]] == [3]
    code, _, err = cli(capsys, f"resume={run}", "logger=tensorboard")  # again: nothing logged twice
    assert code == 0, err
    assert (
        scalars_of(run)["best_fitness"] == got["best_fitness"] and len(scalars_of(run)["test/fitness"]) == 1
    )
