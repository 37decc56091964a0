"""experiment/outside_run (issue 39): the run directory of an algorithm from outside cone_mj, in the
built-ins' layout; its config is a built-in's with the algorithm as method and an `outside` block (absent
from every built-in config); the read side loads it and `cone-mj-report` puts it beside a built-in run."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

import cone_mj
from cone_mj.analysis.results import load_runs
from cone_mj.analysis.teams import setup_of
from cone_mj.experiment.cli import validate
from cone_mj.experiment.outside_run import COLUMNS, OutsideRun
from cone_mj.experiment.summary import team_test
from cone_mj.resolve.config_error import ConfigError
from cone_mj.resolve.config_schema import reference_config
from tests.experiment.helpers import SMOKE, run

FAST = ["protocol=smoke", "workers=0", "protocol.iterations=20", "protocol.generations=1", "render=false"]


@pytest.fixture(scope="module")
def plan():
    return validate(FAST)[1]


def policy_run(run_dir, plan, rows=2):
    """A policy's run, as an RL loop writes it: rows per training iteration, its own column, a policy file."""
    out = OutsideRun(run_dir, plan, "toy-ppo", "policy", 5000, {"lr": 3e-4}, columns=("episode_return",))
    assert out.start() is None
    for i in range(rows):
        out.record(
            {
                "generation": i,
                "best_fitness": 1.0 + i,
                "mean_fitness": 0.5,
                "max_capture_fitness": 0.0,
                "mean_capture_fitness": 0.0,
                "total_evaluations": 2500 * (i + 1),
                "episode_return": -i,
            }
        )
    return out


def test_the_config_is_the_plans_with_the_algorithm_and_the_outside_block(plan, tmp_path):
    assert (
        "outside" not in plan.config and reference_config(plan.config) is plan.config
    )  # built-ins unchanged
    out = policy_run(tmp_path / "r", plan)
    out.close()
    written = yaml.safe_load((tmp_path / "r/config.yaml").read_text())
    assert written["method"] == {**plan.config["method"], "name": "toy-ppo", "params": {"lr": 3e-4}}
    assert written["outside"] == {
        "kind": "policy",
        "budget": 5000,
        "budget_unit": "environment steps",
        "reference_method": "cone",
        "reference_params": {"credit": "participations"},  # conf/method/cone.yaml names its credit
    }
    assert {k: v for k, v in written.items() if k not in ("method", "outside")} == {
        k: v for k, v in plan.config.items() if k != "method"
    }
    assert reference_config(written) == plan.config  # the read side rebuilds the Problem's own evaluator
    assert setup_of(tmp_path / "r").method == "cone"
    with pytest.raises(ConfigError, match="^outside: "):
        reference_config({**written, "outside": {"kind": "policy"}})


def test_a_policy_run_is_read_with_its_file_and_rows(plan, tmp_path):
    out = policy_run(tmp_path / "r", plan)
    team = np.zeros((3, 144))
    s = out.finish(team_test(plan, team), files={"policy.zip": b"PK\x05\x06" + bytes(18)})
    assert (tmp_path / "r/policy.zip").read_bytes()[:4] == b"PK\x05\x06"
    assert not (tmp_path / "r/best_team.npz").exists() and "policy.zip" in s["files"]
    assert s["evaluations"] == 5000 and s["generations_done"] == 2 and s["first_best_fitness"] == 1.0
    runs = load_runs(tmp_path / "r")
    row = runs.runs.iloc[0]
    assert (row["method"], row["outside_kind"], row["outside_budget_unit"]) == (
        "toy-ppo",
        "policy",
        "environment steps",
    )
    assert list(runs.generations["episode_return"]) == [0, -1]
    with pytest.raises(ValueError, match=r"holds a finished run \(summary.json\): give a new run_dir$"):
        OutsideRun(tmp_path / "r", plan, "toy-ppo", "policy", 5000, {"lr": 3e-4}).start()


def test_a_row_cut_mid_write_and_rows_after_the_checkpoint_are_dropped(plan, tmp_path):
    out = policy_run(tmp_path / "r", plan, rows=1)
    out.checkpoint({"w": np.arange(3.0)}, {"iteration": 1})
    out.record({"generation": 1, "best_fitness": 9.0})  # after the checkpoint: done again when resumed
    out.close()
    with open(tmp_path / "r/metrics.csv", "a") as f:
        f.write("2,1.5,")  # killed while appending
    again = OutsideRun(tmp_path / "r", plan, "toy-ppo", "policy", 5000, {"lr": 3e-4}, ("episode_return",))
    state, fields = again.start()
    assert np.array_equal(state["w"], np.arange(3.0)) and fields["iteration"] == 1
    assert [r["generation"] for r in again.rows()] == [0] and again.segments == 2
    again.close()


@pytest.mark.parametrize(
    "call,line",
    [
        (
            lambda o: o.record({"reward": 1}),
            "metrics row key 'reward' is not allowed: give the columns generation, ",
        ),
        (
            lambda o: o.finish({"fitness": 1}),
            "test ['fitness'] is not allowed: give summary.team_test's keys ",
        ),
        (
            lambda o: o.finish(
                dict.fromkeys(
                    (
                        "lifetimes",
                        "fitness",
                        "capture_fitness",
                        "capture_fitness_sd",
                        "lifetimes_with_capture",
                        "capture_per_lifetime",
                    ),
                    0,
                ),
                files={"../x": b""},
            ),
            "file '../x' is not allowed: give a plain file name of no run",
        ),
    ],
)
def test_bad_rows_tests_and_files_are_one_line(plan, tmp_path, call, line):
    out = policy_run(tmp_path / "r", plan, rows=0)
    with pytest.raises(ValueError) as e:
        call(out)
    assert str(e.value).startswith(line)
    assert not (tmp_path / "r/summary.json").exists()
    out.close()


@pytest.mark.parametrize(
    "kind,budget,line",
    [
        ("agent", 10, "kind='agent' is not allowed: give one of problem, policy"),
        ("policy", 0, "budget=0 is not allowed: give a whole number >= 1 of environment steps"),
    ],
)
def test_a_bad_kind_or_budget_is_one_line(plan, tmp_path, kind, budget, line):
    with pytest.raises(ValueError) as e:
        OutsideRun(tmp_path / "r", plan, "x", kind, budget)
    assert str(e.value) == line and not (tmp_path / "r").exists()


def test_the_report_puts_a_problems_run_beside_a_built_in(tmp_path, monkeypatch):
    from cone_mj.analysis.lesion import lesion_run
    from cone_mj.analysis.report import main as report
    from cone_mj.analysis.roles import role_composition

    monkeypatch.chdir(tmp_path)
    assert run(*SMOKE, "protocol.iterations=20", "protocol.generations=1", "hydra.run.dir=runs/cone0") == 0
    fast = {"workers": 0, "protocol__iterations": 20, "protocol__generations": 1}
    with cone_mj.Problem(protocol="smoke", run_dir="runs/my-es0", algorithm="my-es", **fast) as p:
        p.evaluate(np.random.default_rng(0).uniform(0, 1, size=(8, *p.team_shape)))
        p.finish()
    assert report(["runs", "--out", "report", "--no-behaviour"]) == 0  # with the heuristic and random rows
    text = (tmp_path / "report/report.md").read_text()
    assert "Methods: cone, my-es." in text and "| my-es0 | my-es | team2 | 0 | yes |" in text
    assert "| team2 | cone | my-es |" in text  # compared with the built-in in the statistics
    assert load_runs("runs").runs.set_index("run")["method"].to_dict() == {"cone0": "cone", "my-es0": "my-es"}
    assert set(COLUMNS) <= set(load_runs("runs/my-es0").generations.columns)
    # the behaviour tables name it by its own name, not its reference's (cone)
    assert set(role_composition("runs/my-es0", lifetimes=1)["method"]) == {"my-es"}
    assert lesion_run("runs/my-es0", lifetimes=1)["method"] == "my-es"
