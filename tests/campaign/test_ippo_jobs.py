"""A campaign experiment run by IPPO's command (`runner: ippo`, the leaderboard's runs): its job's command,
restart and key match the run IPPO writes, the queue runs one for real and commits its policy in place of a
best team, and a runner that does not exist is one line."""

from __future__ import annotations

import sys

import pytest

from cone_mj import rundir
from cone_mj.analysis.identity import job_key
from cone_mj.campaign import queue as cq
from cone_mj.campaign.spec_file import SpecError, expand, read_spec, states
from cone_mj.resolve.config_schema import migrate

TINY = (
    "[protocol=smoke, protocol.iterations=20, protocol.generations=1, steps=240, worlds=4, ppo.n_steps=20, "
    "ppo.batch_size=80, ppo.n_epochs=1]"
)
SPEC = f"""
experiments:
  rl:
    overrides: {TINY}
    methods: [ippo]
    seeds: [0]
    runner: ippo
"""


def test_an_ippo_job_is_its_command_and_restarts_in_its_run_dir(tmp_path):
    spec = tmp_path / "campaign.yaml"
    spec.write_text(SPEC)
    [job] = expand(read_spec(spec))
    assert job.name == "ippo_team2_seed0" and job.runner == "ippo"
    cmd = job.command(tmp_path / "run")
    assert cmd[:3] == [sys.executable, "-m", "cone_mj.experiment.ippo"] and "seed=0" in cmd
    assert cmd[-1] == f"run_dir={tmp_path / 'run'}" and "method=ippo" not in cmd
    assert job.resume_command(tmp_path / "run") == cmd  # SB3 keeps no rollout state: it starts again


@pytest.mark.parametrize(
    "text, message",
    [
        (
            SPEC.replace("runner: ippo", "runner: ppo"),
            "runner='ppo' is not allowed: give one of cone-mj, ippo",
        ),
        (SPEC.replace("methods: [ippo]", "methods: [cone]"), "(runner ippo with methods: [ippo])"),
    ],
)
def test_a_bad_runner_is_one_line(tmp_path, text, message):
    spec = tmp_path / "campaign.yaml"
    spec.write_text(text)
    with pytest.raises(SpecError) as e:
        read_spec(spec)
    assert message in str(e.value) and "\n" not in str(e.value)


def test_the_queue_runs_an_ippo_job_and_commits_its_policy(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    spec = tmp_path / "campaign.yaml"
    spec.write_text(SPEC)
    work = tmp_path / "work"
    assert cq.main([str(spec), "--work", str(work), "--lanes", "1"]) == 0
    out = capsys.readouterr().out
    assert "rl/ippo_team2_seed0 ended with exit code 0" in out, out
    committed = tmp_path / "runs" / "rl" / "ippo_team2_seed0"
    kept = sorted(p.name for p in committed.iterdir())
    assert kept == sorted(["config.yaml", "metrics.csv", "summary.json", "versions.json", "policy.zip"]), kept
    [job] = expand(read_spec(spec))
    assert job_key(migrate(rundir.read_config(work / "rl" / "ippo_team2_seed0"))) == job.key
    assert [state for _, state, _ in states([job], tmp_path / "runs", work)] == ["done"]
