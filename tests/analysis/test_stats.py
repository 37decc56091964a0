"""The statistics on synthetic data with known answers."""

import numpy as np
import pandas as pd
import pytest

from cone_mj.analysis.stats import cohens_d, compare, describe, pair_test


def synthetic(shifts: dict, n=20, seed=0) -> pd.DataFrame:
    """n runs per method, values normal(10 + shift, 1), every run complete, one team type."""
    rng = np.random.default_rng(seed)
    rows = [{"method": m, "task_tag": "team2", "seed": s, "complete": True, "test_capture_fitness": 10 + d + rng.normal()}
            for m, d in shifts.items() for s in range(n)]
    return pd.DataFrame(rows)


def test_identical_samples_are_not_different():
    x = np.random.default_rng(1).normal(size=20)
    res = pair_test(x, x.copy(), 0.05)
    assert res["t_p"] == pytest.approx(1.0) and not res["t_significant"] and not res["u_significant"]
    assert res["cohens_d"] == 0.0
    zeros = pair_test(np.zeros(5), np.zeros(5), 0.05)  # what smoke runs give: no capture at all
    assert zeros["t_p"] == 1.0 and not zeros["t_significant"]


def test_shifted_samples_differ_at_the_bonferroni_threshold():
    table = compare(synthetic({"ccga": 0.0, "mesp": 0.1, "cone": 3.0}), "test_capture_fitness",
                    order=["ccga", "mesp", "cone"])
    assert len(table) == 3 and (table["comparisons"] == 3).all()
    assert table["threshold"].iloc[0] == pytest.approx(0.05 / 3)
    sig = {(r.a, r.b): r.t_significant for r in table.itertuples()}
    assert sig == {("ccga", "mesp"): False, ("ccga", "cone"): True, ("mesp", "cone"): True}
    assert table.loc[table["b"] == "cone", "u_significant"].all()
    assert (table.loc[table["b"] == "cone", "cohens_d"] < -2).all()


def test_bonferroni_turns_a_marginal_difference_insignificant():
    a = np.random.default_rng(1).normal(size=20)
    b = np.random.default_rng(101).normal(size=20) + 0.7
    alone = pair_test(a, b, 0.05)
    assert 0.05 / 3 < alone["t_p"] < 0.05 and alone["t_significant"]  # p = 0.039
    assert not pair_test(a, b, 0.05 / 3)["t_significant"]


def test_describe_mean_sd_and_ks():
    data = synthetic({"cone": 0.0, "ccga": 1.0}, n=30)
    table = describe(data, "test_capture_fitness", ["task_tag", "method"]).set_index("method")
    assert table.loc["cone", "n"] == 30
    cone = data.loc[data["method"] == "cone", "test_capture_fitness"]
    assert table.loc["cone", "mean"] == pytest.approx(cone.mean())
    assert table.loc["cone", "sd"] == pytest.approx(cone.std(ddof=1))
    assert table["normal"].all()  # normal samples pass KS
    skewed = pd.DataFrame({"method": "x", "task_tag": "t", "complete": True,
                           "test_capture_fitness": np.r_[np.zeros(40), np.full(10, 50.0)]})
    assert not describe(skewed, "test_capture_fitness", ["task_tag", "method"])["normal"].item()


def test_incomplete_runs_are_left_out_and_cohens_d_is_standardised():
    data = synthetic({"cone": 0.0, "cne": 0.0}, n=5)
    data.loc[0, "complete"] = False
    assert describe(data, "test_capture_fitness", ["method"]).set_index("method").loc["cone", "n"] == 4
    assert cohens_d([0, 2], [1, 3]) == pytest.approx(-1 / np.sqrt(2))


def test_data_sets_come_in_natural_order():
    data = pd.concat([synthetic({"cone": 0.0}, n=3).assign(task_tag=t) for t in ("team10", "team2", "team1")])
    assert list(describe(data, "test_capture_fitness", ["task_tag", "method"])["task_tag"]) == ["team1", "team2", "team10"]
