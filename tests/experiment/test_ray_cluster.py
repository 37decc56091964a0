"""eval=ray on a two-node Ray cluster on this machine (ray.cluster_utils.Cluster: a head and a worker node,
one CPU each, one actor on each): the run of eval=local bit for bit, and again when the worker node is killed
in the middle of a generation (its actor's teams are evaluated again on the head's actor; one warning line
names the node); a head killed mid-run ends it in one line, and resume= then finishes it as eval=local's run.
The tests run in order (one cluster: 2 nodes, then the head alone, then none)."""

from __future__ import annotations

import re
import threading
import time

import pytest

from cone_mj.experiment.cli import validate
from cone_mj.experiment.run import run_experiment

from .helpers import same_results

ray = pytest.importorskip("ray")
RUN = ["protocol=smoke", "render=false", "protocol.generations=3", "protocol.iterations=50", "seed=3"]


@pytest.fixture(scope="module")
def cluster():
    from ray.cluster_utils import Cluster

    assert not ray.is_initialized()
    c = Cluster(initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False})
    worker = c.add_node(num_cpus=1)
    c.wait_for_nodes()
    yield c, worker
    if ray.is_initialized():
        ray.shutdown()
    c.shutdown()


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    """The same run on eval=local (two processes)."""
    where = tmp_path_factory.mktemp("local") / "run"
    run_experiment(validate([*RUN, "workers=2"])[1], where)
    return where


def on_cluster(c) -> list[str]:
    return [*RUN, "eval=ray", f"eval.address={c.address}", "workers=2"]


def test_two_nodes_give_the_run_of_eval_local(cluster, local, tmp_path, capsys):
    c, _ = cluster
    assert len([n for n in ray_nodes(c) if n["Alive"]]) == 2
    summary = run_experiment(validate(on_cluster(c))[1], tmp_path / "run")
    assert summary["complete"] and not ray.is_initialized()  # the pool connected, then disconnected
    assert "warning" not in capsys.readouterr().err
    same_results(local, tmp_path / "run")


def test_a_node_killed_mid_generation_changes_nothing(cluster, local, tmp_path, capsys):
    """The worker node is removed (its raylet and actor killed, no grace) 0.3 s into generation 1."""
    c, worker = cluster
    run, killed = tmp_path / "run", []

    def kill_in_generation_1():
        rows = run / "metrics.csv"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (rows.exists() and len(rows.read_text().splitlines()) >= 2):
            time.sleep(0.02)
        time.sleep(0.3)
        killed.append(len(rows.read_text().splitlines()) - 1)  # generations complete when the node went
        c.remove_node(worker, allow_graceful=False)

    killer = threading.Thread(target=kill_in_generation_1, daemon=True)
    killer.start()
    capsys.readouterr()
    summary = run_experiment(validate(on_cluster(c))[1], run)
    killer.join(timeout=30)
    err = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert killed == [1] and summary["complete"]
    assert len(err) == 1, err
    # which actor the worker node holds is Ray's placement (actor 0 or 1), not cone_mj's
    assert re.match(r"cone-mj: warning: Ray actor [01] on node ", err[0]), err[0]
    assert "was lost (its node or process died)" in err[0]
    assert (
        "of generation 1 (genotypes): they are evaluated again on the 1 actor left (the same results)"
        in err[0]
    )
    same_results(local, run)


def test_a_head_that_goes_away_is_one_line_and_resume_finishes_the_run(cluster, local, tmp_path):
    """The head node (its GCS) is removed in generation 1 under a `cone-mj` process: exit 1 with one line
    within seconds (not Ray's own a minute later), generation 0 kept, and resume= on eval=local ends as
    eval=local did."""
    from .helpers import cli_process

    c, _ = cluster  # the worker node went in the test above: the head's one CPU is left
    run = tmp_path / "run"
    job = cli_process(tmp_path, *on_cluster(c)[:-1], "workers=1", f"hydra.run.dir={run}")
    rows, deadline = run / "metrics.csv", time.monotonic() + 120
    while time.monotonic() < deadline and not (rows.exists() and len(rows.read_text().splitlines()) >= 2):
        time.sleep(0.02)
    time.sleep(0.3)
    c.remove_node(c.head_node, allow_graceful=False)
    gone = time.monotonic()
    _, err = job.communicate(timeout=60)
    assert job.returncode == 1 and time.monotonic() - gone < 30
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("cone-mj: error: Ray evaluation actor failed while evaluating teams ")
    assert "the Ray cluster's head went away (its GCS at " in lines[0] and f"resume={run}" in lines[0]
    assert len(rows.read_text().splitlines()) == 2  # generation 0, whole
    run_experiment(validate([*RUN, "workers=2"])[1], run, resume=True)
    same_results(local, run)


def ray_nodes(c) -> list[dict]:
    ray.init(address=c.address, logging_level="ERROR", log_to_driver=False)
    try:
        return ray.nodes()
    finally:
        ray.shutdown()
