"""`cone_mj.Problem` (issue 39): evaluate() is the built-in methods' evaluator on their training starts,
counted against the budget a built-in run spends; score() is summary.json's held-out test; bad input and bad
overrides are one line each."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import cone_mj
from cone_mj.core.seeds import evaluation_seeds, validation_seeds
from tests.experiment.helpers import SMOKE, cli, run, run_dirs

FAST = {"workers": 0, "protocol.iterations": 20}  # in this process, 20-iteration epochs


@pytest.fixture(scope="module")
def problem():
    with cone_mj.Problem(protocol="smoke", seed=3, **FAST) as p:
        yield p


def teams_of(problem, n, seed=0):
    return np.random.default_rng(seed).uniform(*problem.init_range, size=(n, *problem.team_shape))


def test_the_layout_and_the_budget():
    p = cone_mj.Problem(protocol="lab", seed=0, team_type=3)
    assert p.team_shape == (4, 144) and len(p.gene_names) == 144
    assert p.gene_names[:2] == ("h0.ir0", "h0.ir1") and p.gene_names[22:25] == (
        "h0.to_left",
        "h0.to_right",
        "h1.ir0",
    )
    assert p.init_range == (-1.0, 1.0)  # lab's initial genes
    assert p.budget == 50 * p.plan.params.evaluations_per_generation and p.reference_method == "cone"


def test_the_training_starts_are_a_built_in_methods_first_batch():
    for protocol in ("smoke", "lab"):  # lab: one shared start per generation
        p = cone_mj.Problem(protocol=protocol, seed=5)
        request = p.plan.make_method().ask_batch()
        assert np.array_equal(p.training_seeds(len(request.teams)), request.seeds), protocol


def test_evaluate_equals_the_evaluator_on_the_same_teams_and_starts(problem):
    evaluator = problem.plan.factory()
    for generation in range(2):  # each call is the next generation
        assert problem.generation == generation
        teams = teams_of(problem, 4, generation)
        fitness = problem.evaluate(teams)
        expected = evaluator.evaluate(teams, evaluation_seeds(3, generation, 0, 4))
        assert np.array_equal(fitness, expected.team_fitness)
        assert np.array_equal(problem.last_result.fitness, expected.fitness)
    assert problem.evaluations == 8


def test_the_budget_refuses_the_evaluation_past_it():
    with cone_mj.Problem(protocol="smoke", **FAST, **{"protocol.generations": 1}) as p:
        assert p.budget == p.evaluations_per_generation == 73
        p.evaluate(teams_of(p, 70))
        with pytest.raises(ValueError) as e:
            p.evaluate(teams_of(p, 4))
        assert str(e.value) == (
            "evaluating 4 more teams is not allowed: 70 of the budget of 73 team evaluations are spent "
            "(3 left)"
        )
        assert (p.evaluations, p.generation) == (70, 1)  # nothing was evaluated
        p.evaluate(teams_of(p, 3))
        with pytest.raises(
            ValueError, match="^evaluating 1 more teams is not allowed: 73 of the budget of 73 "
        ):
            p.evaluate(teams_of(p, 1))


@pytest.mark.parametrize(
    "teams,line",
    [
        (
            np.zeros((2, 3, 144), int),
            "teams of dtype int64 are not allowed: give floats (float64 or float32)",
        ),
        (np.zeros((3, 144)), "teams of shape (3, 144) are not allowed: give (n, 3, 144), n >= 1"),
        (np.zeros((2, 2, 144)), "teams of shape (2, 2, 144) are not allowed: give (n, 3, 144), n >= 1"),
        (np.zeros((0, 3, 144)), "teams of shape (0, 3, 144) are not allowed: give (n, 3, 144), n >= 1"),
        (np.full((2, 3, 144), np.nan), "teams[0, 0, 0]=nan is not allowed: every gene must be finite"),
    ],
)
def test_bad_teams_are_one_line_each(problem, teams, line):
    spent = problem.evaluations
    with pytest.raises(ValueError) as e:
        problem.evaluate(teams)
    assert str(e.value) == line
    assert problem.evaluations == spent


def test_nan_and_inf_name_the_gene(problem):
    teams = np.zeros((2, 3, 144))
    teams[1, 2, 17] = np.inf
    with pytest.raises(
        ValueError, match=r"^teams\[1, 2, 17\]=inf is not allowed: every gene must be finite$"
    ):
        problem.evaluate(teams)
    with pytest.raises(ValueError, match=r"^team of shape \(2, 3, 144\) is not allowed: give \(3, 144\)$"):
        problem.score(teams)


def test_a_bad_override_is_the_command_lines_line(capsys):
    code, _, err = cli(capsys, "protocol=smok")
    with pytest.raises(ValueError) as e:
        cone_mj.Problem(protocol="smok")
    assert code == 2 and err.strip() == f"cone-mj: error: {e.value}"
    with pytest.raises(
        ValueError, match=r"^task.team_type=99 is not allowed: it must be an integer in 1-10$"
    ):
        cone_mj.Problem(protocol="smoke", team_type=99)


def test_score_of_a_built_in_runs_best_team_is_its_summary_test(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shaped = {"protocol.iterations": 20, "protocol.approach_weight": 0.3}  # a fitness above 0 to compare
    assert run(*SMOKE, "seed=2", *(f"{k}={v}" for k, v in shaped.items())) == 0
    (run_dir,) = run_dirs(tmp_path)
    summary = json.loads((run_dir / "summary.json").read_text())
    with np.load(run_dir / "best_team.npz", allow_pickle=False) as f:
        team = f["team"]
    p = cone_mj.Problem(protocol="smoke", seed=2, workers=0, **shaped)
    assert summary["test"]["fitness"] > 0
    assert p.score(team) == summary["test"]
    assert p.budget == summary["evaluations"]  # what the built-in run spent


def test_validate_is_the_built_ins_candidate_score(problem):
    team = teams_of(problem, 1, 7)[0]
    seeds = validation_seeds(3, problem.plan.params.validation_lifetimes)
    result = problem.plan.factory().evaluate(np.repeat(team[None], len(seeds), axis=0), seeds)
    spent = problem.evaluations
    assert problem.validate(team) == float(np.mean(result.team_fitness))
    assert problem.evaluations == spent and problem.validation_evaluations == len(seeds)  # not the budget's


def test_import_cone_mj_stays_cheap_and_problem_is_public():
    code = (
        "import sys, cone_mj; print(sorted(m for m in ('hydra', 'mujoco', 'cone_mj.experiment') "
        "if m in sys.modules)); from cone_mj.experiment.problem import Problem; "
        "print(cone_mj.Problem is Problem)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["[]", "True"]
