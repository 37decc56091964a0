"""eval=ray (a local Ray with num_cpus=2, started by the pool) gives the same run as eval=local."""

from cone_mj.experiment.cli import validate
from cone_mj.experiment.run import run_experiment

from .helpers import same_results


def test_eval_ray_equals_eval_local(tmp_path):
    import ray

    smoke = ["protocol=smoke", "protocol.generations=2", "seed=11", "workers=2"]
    local, remote = tmp_path / "local", tmp_path / "ray"
    local.mkdir()
    remote.mkdir()
    run_experiment(validate(smoke)[1], local)
    try:
        # ray.init(num_cpus=2) ... shutdown
        summary = run_experiment(validate([*smoke, "eval=ray"])[1], remote)
    finally:
        if ray.is_initialized():
            ray.shutdown()
    assert not ray.is_initialized()
    assert summary["complete"]
    same_results(local, remote)


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_address_ends_in_one_line_at_once(tmp_path):
    """Nothing listening at eval.address: exit 1 within seconds, one line, no run directory (ray.init alone
    retries for many minutes, printing Ray's GCS warnings)."""
    import subprocess
    import sys
    import time

    started = time.monotonic()
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "cone_mj",
            "protocol=smoke",
            "eval=ray",
            f"eval.address=127.0.0.1:{_free_port()}",
            "workers=1",
            "hydra.run.dir=run",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert time.monotonic() - started < 30
    assert done.returncode == 1
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith(
        "cone-mj: error: eval=ray: the evaluation backend did not start: no Ray cluster answers "
        "at eval.address=127.0.0.1:"
    )
    assert not (tmp_path / "run").exists()


def test_reach_bounds_every_way_an_address_fails():
    """Refused, silent (accepted but no reply) and not-gRPC addresses each give one line within the
    timeout."""
    import socket
    import threading
    import time

    import pytest

    from cone_mj.evaluate.pools.ray_address import reach

    with pytest.raises(RuntimeError, match=r"^no Ray cluster answers at eval.address=127.0.0.1:\d+: "):
        reach(f"127.0.0.1:{_free_port()}", 2.0)
    with socket.socket() as silent:  # the kernel accepts the connection; nobody ever answers
        silent.bind(("127.0.0.1", 0))
        silent.listen(1)
        port = silent.getsockname()[1]
        started = time.monotonic()
        with pytest.raises(RuntimeError, match=r"no reply within 0.5 s"):
            reach(f"ray://127.0.0.1:{port}", 0.5)
        assert time.monotonic() - started < 5
    with socket.socket() as http:  # an HTTP/1 server (e.g. the dashboard's port 8265)
        http.bind(("127.0.0.1", 0))
        http.listen(1)

        def answer():
            conn, _ = http.accept()
            with conn:
                conn.recv(64)
                conn.sendall(b"HTTP/1.1 400 Bad Request\r\n\r\n")

        threading.Thread(target=answer, daemon=True).start()
        with pytest.raises(RuntimeError, match=r"answers but is not a Ray cluster"):
            reach(f"127.0.0.1:{http.getsockname()[1]}", 2.0)
    reach("local")  # starts a new local Ray: nothing to probe


def test_reach_accepts_a_running_cluster():
    """A real Ray GCS passes the probe (its gRPC server answers the HTTP/2 preface)."""
    import ray

    from cone_mj.evaluate.pools.ray_address import reach

    assert not ray.is_initialized()
    ray.init(address="local", num_cpus=1, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    try:
        reach(ray.get_runtime_context().gcs_address, 5.0)
    finally:
        ray.shutdown()


def test_eval_ray_without_an_address_starts_its_own_ray_beside_another_one(tmp_path, monkeypatch):
    """A Ray cluster already running on this machine (`ray start`, another test's Cluster) is not joined by
    eval.address=null: that would refuse num_cpus ("When connecting to an existing cluster ...")."""
    import ray
    from ray.cluster_utils import Cluster

    from cone_mj.evaluate.pools.ray import RayEvaluationPool
    from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator

    other = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    try:
        pool = RayEvaluationPool(SyntheticTeamEvaluator, n_workers=1)
        try:
            assert len(pool.nodes) == 1 and ray.get_runtime_context().gcs_address != other.address
        finally:
            pool.close()
    finally:
        other.shutdown()
    assert not ray.is_initialized()
