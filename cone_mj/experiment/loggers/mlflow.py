"""logger=mlflow: one MLflow run per run directory (a sweep: one experiment), in a sqlite store runs/mlflow/
beside the runs unless logger.tracking_uri names another store or a server; resume= reopens the same run
id."""

from __future__ import annotations

import logging
import os
import socket
import time
from pathlib import Path
from urllib.parse import urlparse

STORE = "mlflow"  # runs/mlflow/: mlflow.db and artifacts/
PROBE_TIMEOUT = 5.0  # seconds a tracking server gets to accept a connection at the start
BATCH = 100  # parameters per log_batch call (MLflow's limit)


def default_store(run_dir: Path) -> Path:
    """runs/mlflow/ of the nearest `runs` folder above the run directory, else mlflow/ beside the run
    directory."""
    here = Path(run_dir).resolve()
    for parent in here.parents:
        if parent.name == "runs":
            return parent / STORE
    return here.parent / STORE


def probe(uri: str, timeout: float = PROBE_TIMEOUT) -> None:
    """A tracking server at an http(s) URI must accept a connection within `timeout` (MLflow would retry for
    minutes); ConnectionError, one line, otherwise."""
    parsed = urlparse(uri)
    if parsed.scheme not in ("http", "https"):
        return
    port = parsed.port or (443 if parsed.scheme == "https" else 80)
    try:
        socket.create_connection((parsed.hostname, port), timeout=timeout).close()
    except OSError as e:
        raise ConnectionError(
            f"no tracking server answers at logger.tracking_uri={uri}: {getattr(e, 'strerror', None) or e}"
        ) from None


class MLflowLogger:
    def __init__(self, settings: dict, ctx, saved: dict):
        # a server that goes away: seconds, not minutes
        os.environ.setdefault("MLFLOW_HTTP_REQUEST_MAX_RETRIES", "1")
        os.environ.setdefault("MLFLOW_HTTP_REQUEST_TIMEOUT", "10")
        from mlflow.entities import Metric, Param
        from mlflow.tracking import MlflowClient

        for name in ("mlflow", "alembic"):  # after mlflow's import, which sets its own level (INFO)
            logging.getLogger(name).setLevel(logging.WARNING)
        self._metric, store = Metric, None
        uri = saved.get("tracking_uri") or settings.get("tracking_uri")
        if uri is None:
            store = default_store(ctx.run_dir)
            store.mkdir(parents=True, exist_ok=True)
            uri = f"sqlite:///{store / 'mlflow.db'}"
        # artifacts beside the database, never ./mlruns of the working directory
        elif uri.startswith("sqlite:///"):
            store = Path(uri.removeprefix("sqlite:///")).parent
        probe(uri)
        self.uri, self.client = uri, MlflowClient(tracking_uri=uri)
        self.run_id = saved.get("run_id")
        if self.run_id is not None:
            self.client.update_run(self.run_id, status="RUNNING")
            return
        name = settings.get("experiment") or ctx.group or "cone_mj"
        self.experiment_id = self._experiment(name, store)
        run = self.client.create_run(
            self.experiment_id, run_name=ctx.name, tags={"cone_mj.run_dir": str(Path(ctx.run_dir).resolve())}
        )
        self.run_id = run.info.run_id
        items = [Param(k, v[:6000]) for k, v in ctx.params.items()]
        for i in range(0, len(items), BATCH):
            self.client.log_batch(self.run_id, params=items[i : i + BATCH])

    def _experiment(self, name: str, store: Path | None) -> str:
        found = self.client.get_experiment_by_name(name)
        if found is not None:
            return found.experiment_id
        where = None if store is None else (store / "artifacts" / name.replace("/", "_")).as_uri()
        try:
            return self.client.create_experiment(name, artifact_location=where)
        except Exception:  # another job of the sweep created it first
            found = self.client.get_experiment_by_name(name)
            if found is None:
                raise
            return found.experiment_id

    def state(self) -> dict:
        return {"tracking_uri": self.uri, "run_id": self.run_id}

    def last_step(self) -> int | None:
        steps = [m.step for m in self.client.get_metric_history(self.run_id, "generation")]
        return max(steps) if steps else None

    def log(self, step: int, values: dict) -> None:
        ms = int(time.time() * 1000)
        self.client.log_batch(self.run_id, metrics=[self._metric(k, v, ms, step) for k, v in values.items()])

    def finish(self, test: dict, step: int, files: list) -> None:
        self.log(step, test)
        for f in files:
            self.client.log_artifact(self.run_id, str(f))
        self.client.set_terminated(self.run_id, "FINISHED")

    def close(self, complete: bool) -> None:
        if not complete:
            self.client.set_terminated(self.run_id, "KILLED")  # resume= sets it RUNNING again


def open_logger(settings: dict, ctx, saved: dict) -> MLflowLogger:
    return MLflowLogger(settings, ctx, saved)
