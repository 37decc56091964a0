"""IPPO's command (issue 39): a tiny training writes the run directory (config with the outside block, rows,
summary.json's test of the saved policy, policy.zip), the report reads it beside a built-in run, the same
seed trains the same policy, bad command lines are one line with nothing written, and the budget's rule."""

from __future__ import annotations

import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")

from cone_mj.analysis.results import load_runs  # noqa: E402
from cone_mj.experiment.cli import validate  # noqa: E402
from cone_mj.experiment.ippo import default_steps, main  # noqa: E402
from cone_mj.experiment.rl.policy_file import POLICY, load_policy  # noqa: E402
from cone_mj.experiment.rl.scoring import policy_test, sb3_actions  # noqa: E402
from cone_mj.experiment.rl.training import train  # noqa: E402
from tests.experiment.helpers import metrics_without_wall_time, run  # noqa: E402

# the built-in smoke run's world, one generation: the IPPO run is compared with it in one data set
FAST = ["protocol=smoke", "protocol.iterations=20", "protocol.generations=1"]
TINY = ["steps=240", "worlds=4", "ppo.n_steps=20", "ppo.batch_size=80", "ppo.n_epochs=1", "team_type=2"]


@pytest.fixture(scope="module")
def ippo_dir(tmp_path_factory):
    runs = tmp_path_factory.mktemp("runs")
    assert main([*FAST, *TINY, f"run_dir={runs / 'ippo0'}"]) == 0
    return runs / "ippo0"


def test_training_writes_the_run_directory_with_the_policy_beside_it(ippo_dir):
    config = yaml.safe_load((ippo_dir / "config.yaml").read_text())
    assert config["method"]["name"] == "ippo" and config["method"]["params"]["worlds"] == 4
    assert config["outside"] == {
        "kind": "policy",
        "budget": 240,
        "budget_unit": "environment steps",
        "reference_method": "cone",
        "reference_params": {"credit": "participations"},  # conf/method/cone.yaml names its credit
    }
    summary = yaml.safe_load((ippo_dir / "summary.json").read_text())
    assert summary["env_steps"] == 240 and summary["agent_steps"] == 720  # 3 predators act in each step
    assert summary["iterations"] == 240 and summary["generations_done"] == 1 and POLICY in summary["files"]
    assert summary["best_chosen_by"] == "validation on 5 lifetimes"
    assert set(summary["versions"]) >= {"stable-baselines3", "torch"}
    # the policy saved is the policy scored: scored again from its file, the same test
    plan = validate([*FAST, "task.team_type=2"])[1]
    assert policy_test(plan, sb3_actions(load_policy(ippo_dir / POLICY))) == summary["test"]


def test_the_report_reads_an_ippo_run_beside_a_built_in(ippo_dir, tmp_path, monkeypatch):
    from cone_mj.analysis.report import main as report

    monkeypatch.chdir(ippo_dir.parent)
    assert run(*FAST, "method=cne", "workers=0", "render=false", "hydra.run.dir=cne0") == 0
    runs = load_runs(ippo_dir.parent).runs.set_index("run")
    assert runs["method"].to_dict() == {"cne0": "cne", "ippo0": "ippo"}
    assert runs.loc["ippo0", "outside_budget_unit"] == "environment steps"
    assert runs.loc["ippo0", "test_lifetimes"] == runs.loc["cne0", "test_lifetimes"] == 10
    assert report([str(ippo_dir.parent), "--out", str(tmp_path / "report"), "--no-behaviour"]) == 0
    text = (tmp_path / "report/report.md").read_text()
    assert "Methods: cne, ippo." in text and "| ippo0 | ippo | team2 | 0 | yes |" in text
    assert "| team2 | cne | ippo |" in text  # compared with the built-in in the statistics


def test_a_finished_run_dir_is_refused_and_a_killed_run_starts_again_in_its_own(ippo_dir, tmp_path, capsys):
    assert main([*FAST, *TINY, f"run_dir={ippo_dir}"]) == 2
    assert "holds a finished run (summary.json): give a new run_dir" in capsys.readouterr().err
    killed = tmp_path / "killed"
    shutil.copytree(ippo_dir, killed)
    (killed / "summary.json").unlink()
    (killed / POLICY).unlink()
    with open(killed / "metrics.csv", "a") as f:
        f.write("1,2.5,")  # killed while appending a row
    assert main([*FAST, *TINY, f"run_dir={killed}"]) == 0  # no checkpoint: training starts from step 0
    again, first = (yaml.safe_load((d / "summary.json").read_text()) for d in (killed, ippo_dir))
    assert again["test"] == first["test"] and (killed / POLICY).is_file()
    assert metrics_without_wall_time(killed) == metrics_without_wall_time(ippo_dir)


def _weights(model) -> dict:
    return {k: v.numpy().copy() for k, v in model.policy.state_dict().items()}


def test_the_same_seed_trains_the_same_policy():
    """SB3 + torch on the CPU with one thread (train sets it) and the worlds' own seeds: bit for bit."""
    plan = validate([*FAST, "task.team_type=2"])[1]
    tiny = dict(worlds=2, ppo=dict(n_steps=20, batch_size=40, n_epochs=2), rows=1)
    first, again = (_weights(train(plan, 80, **tiny)[0]) for _ in range(2))
    other = _weights(train(validate([*FAST, "task.team_type=2", "seed=1"])[1], 80, **tiny)[0])
    assert all(np.array_equal(first[k], again[k]) for k in first)
    assert not all(np.array_equal(first[k], other[k]) for k in first)


@pytest.mark.parametrize(
    "args,line",
    [
        (["steps"], "'steps' is not allowed: give key=value (e.g. steps=100000 or protocol=lab)"),
        (["steps=0"], "steps=0 is not allowed: it must be an integer >= 1"),
        (["steps=many"], "steps='many' is not allowed: it must be an integer >= 1"),
        (["worlds=0"], "worlds=0 is not allowed: it must be an integer in 1-4096"),
        (["ppo.lr=0.1"], "ppo.lr is not allowed: the PPO keys are ppo.n_steps, ppo.batch_size, "),
        (["ppo.n_steps=1.5"], "ppo.n_steps=1.5 is not allowed: it must be an integer >= 1"),
        (["ppo.gamma=1.5"], "ppo.gamma=1.5 is not allowed: it must be a number in [0, 1]"),
        (["task=validation", "task_id=1", "worlds=1", "ppo.n_steps=1"], "worlds=1 is not allowed with ppo"),
        (["ppo.net_arch=[64,0]"], "ppo.net_arch=[64, 0] is not allowed: give a list of layer sizes >= 1"),
        (["resume=x"], "resume= is not allowed: an IPPO run starts again in its run_dir (run_dir=DIR)"),
        (["protocol=nope"], "protocol=nope"),
        (["team_type=11"], "task.team_type=11 is not allowed"),
    ],
)
def test_a_bad_command_line_is_one_line_and_writes_nothing(tmp_path, capsys, args, line):
    assert main([*FAST, *args, f"run_dir={tmp_path / 'r'}"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"python -m cone_mj.experiment.ippo: error: {line}"), err
    assert err.count("\n") == 1 and not (tmp_path / "r").exists()


def test_the_budget_is_a_third_of_a_built_in_runs_iterations():
    """docs/rl.md: lab team type 2: 50 x 602 evaluations of 2 x 300 iterations (18.06 M) give 6.02 M steps."""
    assert default_steps(validate(["protocol=lab", "task.team_type=2"])[1]) == 6_020_000


def test_without_stable_baselines3_training_is_one_line_naming_the_extra(tmp_path):
    code = (
        "import sys; sys.modules['stable_baselines3'] = None\n"
        "from cone_mj.experiment.ippo import main\n"
        "sys.exit(main(['protocol=smoke', 'steps=10', 'run_dir=' + sys.argv[1]]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "r")], capture_output=True, text=True)
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and not (tmp_path / "r").exists(), out.stderr
    assert "needs stable-baselines3, which is not installed: pip install -e '.[rl]'" in out.stderr
