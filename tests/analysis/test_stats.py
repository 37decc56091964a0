"""The statistics on synthetic data and textbook examples with known answers."""

import numpy as np
import pandas as pd
import pytest

from cone_mj.analysis import inference
from cone_mj.analysis.stats import cohens_d, compare, describe, ks_normal, pair_test


def synthetic(shifts: dict, n=20, seed=0) -> pd.DataFrame:
    """n runs per method, values normal(10 + shift, 1), every run complete, one team type."""
    rng = np.random.default_rng(seed)
    rows = [
        {
            "method": m,
            "task_tag": "team2",
            "seed": s,
            "complete": True,
            "test_capture_fitness": 10 + d + rng.normal(),
        }
        for m, d in shifts.items()
        for s in range(n)
    ]
    return pd.DataFrame(rows)


def test_identical_samples_are_not_different():
    x = np.random.default_rng(1).normal(size=20)
    res = pair_test(x, x.copy(), 0.05)
    assert res["t_p"] == pytest.approx(1.0) and not res["t_significant"] and not res["u_significant"]
    assert res["cohens_d"] == 0.0
    zeros = pair_test(np.zeros(5), np.zeros(5), 0.05)  # what smoke runs give: no capture at all
    assert zeros["t_p"] == 1.0 and not zeros["t_significant"]


def test_shifted_samples_differ_at_the_bonferroni_threshold():
    table = compare(
        synthetic({"ccga": 0.0, "mesp": 0.1, "cone": 3.0}),
        "test_capture_fitness",
        order=["ccga", "mesp", "cone"],
    )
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
    skewed = pd.DataFrame(
        {
            "method": "x",
            "task_tag": "t",
            "complete": True,
            "test_capture_fitness": np.r_[np.zeros(40), np.full(10, 50.0)],
        }
    )
    assert not describe(skewed, "test_capture_fitness", ["task_tag", "method"])["normal"].item()


def test_incomplete_runs_are_left_out_and_cohens_d_is_standardised():
    data = synthetic({"cone": 0.0, "cne": 0.0}, n=5)
    data.loc[0, "complete"] = False
    assert describe(data, "test_capture_fitness", ["method"]).set_index("method").loc["cone", "n"] == 4
    assert cohens_d([0, 2], [1, 3]) == pytest.approx(-1 / np.sqrt(2))


def test_data_sets_come_in_natural_order():
    data = pd.concat([synthetic({"cone": 0.0}, n=3).assign(task_tag=t) for t in ("team10", "team2", "team1")])
    assert list(describe(data, "test_capture_fitness", ["task_tag", "method"])["task_tag"]) == [
        "team1",
        "team2",
        "team10",
    ]


# -- the tests that decide (cone_mj.analysis.inference)
# -------------------------------------------------------------
# Wikipedia, "Welch's t-test", example 2
UNEQUAL_A = [
    17.2,
    20.9,
    22.6,
    18.1,
    21.7,
    21.4,
    23.5,
    24.2,
    14.7,
    21.8,
]
UNEQUAL_B = [
    21.5,
    22.8,
    21.0,
    23.0,
    21.6,
    23.6,
    22.5,
    20.7,
    23.4,
    21.8,
    20.7,
    21.7,
    21.5,
    22.5,
    23.6,
    21.5,
    22.5,
    23.5,
    21.5,
    21.8,
]


def test_welch_on_the_textbook_example_and_student_stays_the_papers_column():
    """Unequal variances and sizes: Welch t = -1.57 (df 9.9), p = 0.149; Student's pooled t = -2.10, p =
    0.045."""
    t, p = inference.welch(UNEQUAL_A, UNEQUAL_B)
    assert (round(t, 2), round(p, 3)) == (-1.57, 0.149)
    assert tuple(round(v, 3) for v in inference.student(UNEQUAL_A, UNEQUAL_B)) == (-2.1, 0.045)
    res = pair_test(UNEQUAL_A, UNEQUAL_B, 0.05)
    assert res["test"] == "welch" and res["p"] == pytest.approx(p) and not res["significant"]
    # the paper's test would call it
    assert res["t_p"] == pytest.approx(0.0449, abs=1e-4) and res["t_significant"]


def test_the_exact_u_smallest_p_for_5_vs_5_is_0_0079_with_or_without_ties():
    """One rule: exact without ties, a permutation test with ties; a complete separation reads 2 / 252 either
    way (the normal approximation gave 0.011 with ties)."""
    u, p, rule = inference.mann_whitney([1.0, 2, 3, 4, 5], [6.0, 7, 8, 9, 10])
    assert (u, round(p, 4), rule) == (0.0, 0.0079, "exact") and p == pytest.approx(2 / 252)
    # H2 CONE vs CNE
    u, p, rule = inference.mann_whitney([0.0, 1.2, 0, 0, 0.15], [43.2, 62.3, 59.9, 30.75, 32.65])
    assert (u, rule) == (0.0, "permutation") and p == pytest.approx(2 / 252)
    assert inference.mann_whitney(np.zeros(5), np.zeros(5))[1:] == (1.0, "permutation")


def test_the_stratified_bootstrap_interval_covers_a_normal_samples_mean_about_95_percent_of_the_time(
    monkeypatch,
):
    monkeypatch.setattr(inference, "RESAMPLES", 2000)
    rng = np.random.default_rng(7)
    covered = []
    for _ in range(200):
        x = rng.normal(10.0, 2.0, 30)
        _, low, high = inference.iqm_interval(x[:15], x[15:])  # two strata of one distribution
        covered.append(low <= 10.0 <= high)
    assert 0.88 <= np.mean(covered) <= 0.99


def test_iqm_and_the_probability_of_improvement():
    assert inference.iqm_interval([0.0, 1, 2, 3, 100])[0] == pytest.approx(2.0)  # the middle half: 1, 2, 3
    # ties count half
    assert inference.improvement_interval([1.0, 2, 3], [0.0, 2, 4])[0] == pytest.approx(4.5 / 9)
    assert inference.improvement_interval([5.0, 6, 7], [1.0, 2, 3]) == (1.0, 1.0, 1.0)
    p, low, high = inference.improvement_interval([1.0, 3, 5, 7], [2.0, 4, 6, 8])
    assert p == pytest.approx(6 / 16) and low < p < high


def test_tost_finds_two_equal_samples_equivalent_and_two_different_ones_not():
    rng = np.random.default_rng(0)
    a, b = rng.normal(50, 1, 10), rng.normal(50, 1, 10)
    assert inference.tost(a, b, 2.0) < 0.01
    assert inference.tost(a, b + 10, 2.0) > 0.5
    assert inference.tost(a, a + 0.5, 2.0, pairs=(a, a + 0.5)) == 0.0  # a constant paired difference inside
    assert inference.tost(np.zeros(5), np.zeros(5), 10.0) == 0.0


def test_shapiro_wilk_rejects_a_zero_heavy_sample_the_papers_ks_passes():
    """H2's CONE (mostly zeros): Shapiro-Wilk p = 0.0017, the paper's KS p = 0.33 (it standardises with the
    sample's own mean and sd)."""
    cone = [0.0, 1.2, 0.0, 0.0, 0.15]
    assert inference.shapiro(cone)[1] == pytest.approx(0.00167, abs=1e-5)
    assert ks_normal(np.array(cone))[1] > 0.3
    table = describe(
        pd.DataFrame({"method": "cone", "complete": True, "test_capture_fitness": cone}),
        "test_capture_fitness",
        ["method"],
    )
    assert not table["normal"].item() and table["ks_p"].item() > 0.3
