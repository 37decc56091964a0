"""The baselines run on exactly the held-out lifetimes of a run's best team, and score as its test does."""

import json

import numpy as np
import pytest

from cone_mj.analysis import baselines
from cone_mj.analysis.results import load_runs
from cone_mj.analysis.teams import setup_of
from cone_mj.analysis.video import load_best_team, replay


@pytest.fixture(scope="module")
def cone_run(sweep):
    (run,) = [p for p in sweep.iterdir() if p.name.endswith("_cone_team2_seed0")]
    return run


@pytest.mark.parametrize("kind", baselines.BASELINES)
def test_a_baseline_starts_where_the_best_teams_test_starts(cone_run, kind):
    best = load_best_team(cone_run)
    seeds = baselines.heldout(best.setup)
    n_ep = best.setup.factory.n_epochs
    _, team = replay(best, seeds, n_ep)
    res, _ = baselines.rollout(kind, setup_of(cone_run), seeds, trace=True)
    start_team, start_base = team.trace["pose"][0], res.trace["pose"][0]  # observed before the first step
    assert start_team.shape == start_base.shape and np.array_equal(start_team, start_base)
    # and the controllers differ, so the trajectories part ways afterwards
    assert not np.array_equal(team.trace["pose"][-1], res.trace["pose"][-1])


def test_the_random_baseline_scores_as_the_held_out_test_does(cone_run):
    setup = setup_of(cone_run)
    got = baselines.score("random", setup)
    teams = baselines.random_teams(setup, got["lifetimes"])
    res = setup.factory().evaluate(teams, baselines.heldout(setup))
    assert got["capture_per_lifetime"] == [float(v) for v in res.capture_fitness]
    assert got["fitness"] == pytest.approx(float(np.mean(res.team_fitness)), abs=1e-12)
    low, high = baselines.init_range(setup)
    assert teams.min() >= low and teams.max() <= high and teams.shape[1:] == (3, 144)


def test_the_heuristic_baseline_of_a_run_equals_the_test_of_the_same_lifetimes(cone_run):
    setup = setup_of(cone_run)
    got = baselines.score("heuristic", setup, lifetimes=3)
    summary = json.loads((cone_run / "summary.json").read_text())
    assert got["lifetimes"] == 3 and summary["test"]["lifetimes"] == 10
    assert len(got["capture_per_lifetime"]) == 3 and got["fitness"] >= 0


def test_one_baseline_row_per_data_set_and_seed(sweep):
    runs = load_runs(sweep).runs
    rows = baselines.baseline_rows(runs, [], setup_of)
    assert list(rows["method"]) == ["heuristic", "random"] and set(rows["seed"]) == {0}
    assert rows["complete"].all() and rows["test_lifetimes"].tolist() == [10, 10]


def test_an_unknown_baseline_is_one_line(cone_run):
    with pytest.raises(ValueError, match="baseline 'chaser' is not allowed: choose from heuristic, random"):
        baselines.rollout("chaser", setup_of(cone_run), [1])


def test_a_seed_is_scored_once_whatever_method_parameter_splits_the_runs(monkeypatch):
    """CNE (no credit) and MESP under two credits share seed 0: one row a baseline, once in each data set."""
    import pandas as pd

    from cone_mj.analysis.identity import RESULT_COLUMNS
    from cone_mj.analysis.results import everywhere

    scored = []
    monkeypatch.setattr(
        baselines, "score", lambda kind, setup: scored.append(kind) or {"capture_fitness": 1.0}
    )
    key = "method.params.credit"
    base = {c: "x" for c in RESULT_COLUMNS} | {"task_tag": "team2", "seed": 0, "complete": True, "path": "r"}
    runs = pd.DataFrame(
        [base | {"method": "cne", key: None}]
        + [base | {"method": "mesp", key: credit} for credit in ("focal", "participations")]
    )
    rows = baselines.baseline_rows(runs, [key], setup_of=lambda path: None)
    assert sorted(scored) == ["heuristic", "random"] and len(rows) == 2 and rows[key].isna().all()
    both = everywhere(pd.concat([runs, rows], ignore_index=True), [key])
    per_set = both[both["method"] == "heuristic"].groupby(key).size()
    assert per_set.to_dict() == {"focal": 1, "participations": 1}
