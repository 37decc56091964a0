"""Parking: --park stops the queues on a work directory and copies their interrupted runs (checkpoints too)
onto storage outside the repository, from where the next queue, on any machine, resumes them bit for bit."""

from __future__ import annotations

import json

from cone_mj import rundir
from cone_mj.campaign import parking
from cone_mj.campaign import queue as cq
from tests.campaign.test_queue import SPEC


def test_a_parked_run_resumes_on_another_machine_and_equals_an_uninterrupted_one(tmp_path, capsys):
    """--park stops the queue mid-run and copies the interrupted run (checkpoint too) into --park-dir; with
    the work directory gone (a new machine), the next queue given --park-dir copies it back, resumes it,
    collects it and deletes the parked copy, and the committed run equals one run without a stop."""
    import signal
    import subprocess
    import sys
    import time

    from tests.experiment.helpers import cli, same_results

    spec = tmp_path / "campaign.yaml"
    spec.write_text(
        SPEC.replace("methods: [cne, ccga]", "methods: [cne]")
        .replace("seeds: [0, 1]", "seeds: [0]")
        .replace("protocol.generations=1", "protocol.generations=6")
    )
    work, parked = tmp_path / "work", tmp_path / "parked" / "tiny" / "cne_team2_seed0"
    proc = subprocess.Popen(
        [sys.executable, "-m", "cone_mj.campaign.queue", str(spec), "--work", str(work), "--lanes", "1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    state = work / "tiny" / "cne_team2_seed0" / "checkpoint" / "state.json"
    deadline = time.monotonic() + 240
    while not (state.is_file() and json.loads(state.read_text())["runner"]["generation"] >= 2):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    park = ["--park-dir", str(tmp_path / "parked")]
    assert cq.main([str(spec), "--work", str(work), "--park", *park]) == 0
    out = capsys.readouterr().out
    assert proc.wait(timeout=60) == 128 + signal.SIGTERM, proc.communicate()
    assert "stopped; the same command continues" in proc.communicate()[0]
    assert f"stopped the queue {proc.pid}" in out and f"-> {parked}" in out, out
    assert (parked / "checkpoint" / "state.json").is_file() and not (parked / rundir.LOCK).exists()
    assert not (parked / rundir.SUMMARY).exists() and 2 <= parking.rows(parked) < 6
    assert cq.main([str(spec), "--work", str(work), "--park", *park]) == 0  # again: nothing newer to keep
    assert "already parked" in capsys.readouterr().out

    import shutil

    shutil.rmtree(work)  # the machine is gone; the repository (runs/) and the parking storage are not
    assert cq.main([str(spec), "--work", str(work), "--dry-run", *park]) == 0
    assert f"unpark   tiny/cne_team2_seed0  {parked}" in capsys.readouterr().out
    assert cq.main([str(spec), "--work", str(work), "--lanes", "1", *park]) == 0
    out = capsys.readouterr().out
    assert "unparked into" in out and "its parked copy" in out and not parked.exists(), out
    committed = tmp_path / "runs" / "tiny" / "cne_team2_seed0"
    assert json.loads((committed / rundir.SUMMARY).read_text())["segments"] == 2

    straight = tmp_path / "straight"
    code, _, err = cli(
        capsys,
        "protocol=smoke",
        "protocol.generations=6",
        "render=false",
        "method=cne",
        "seed=0",
        "workers=1",
        f"hydra.run.dir={straight}",
    )
    assert code == 0, err
    same_results(straight, committed)


def test_parking_needs_a_directory_outside_the_repository(tmp_path, capsys):
    """Parked runs hold checkpoints, which a campaign never commits: --park without --park-dir, or with one
    inside a git work tree, is one line and parks nothing."""
    (tmp_path / "campaign.yaml").write_text(SPEC)
    (tmp_path / "repo" / ".git").mkdir(parents=True)
    for args, message in (
        (["--park"], "--park needs --park-dir DIR"),
        (["--park", "--park-dir", str(tmp_path / "repo" / "parked")], "inside a git repository"),
    ):
        code = cq.main([str(tmp_path / "campaign.yaml"), "--work", str(tmp_path / "w"), *args])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "repo" / "parked").exists()
