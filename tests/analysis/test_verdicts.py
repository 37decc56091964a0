"""Verdicts: supported, refuted and undecided from the paper's tests, and the seeds a decisive run would need."""

import math

import numpy as np
import pandas as pd
import pytest

from cone_mj.analysis import verdicts


def frame(values: dict[str, list[float]], protocol: str = "lab") -> pd.DataFrame:
    rows = [{"method": m, "series": m, "complete": True, "protocol": protocol, "seed": i, "test_capture_fitness": v}
            for m, vs in values.items() for i, v in enumerate(vs)]
    return pd.DataFrame(rows)


@pytest.mark.parametrize(("d", "n"), [(1.0, 17), (0.5, 64), (0.8, 26)])
def test_seeds_for_power_match_the_textbook_table(d, n):
    assert verdicts.seeds_for_power(d, 0.05) == n  # Cohen (1988): two-sided alpha 0.05, power 0.8


def test_seeds_for_power_of_no_difference_and_of_no_estimate():
    assert math.isinf(verdicts.seeds_for_power(0.0, 0.05))
    assert math.isnan(verdicts.seeds_for_power(float("nan"), 0.05))
    assert verdicts.seeds_for_power(3.0, 0.05 / 6) < verdicts.seeds_for_power(1.0, 0.05 / 6)


def test_cone_far_above_every_rival_is_supported():
    v = verdicts.judge(frame({"cone": [100, 102, 98, 101, 99], "cne": [10, 12, 8, 11, 9], "ccga": [20, 21, 19, 22, 18],
                              "heuristic": [50, 51, 49, 52, 48]}), "cone")  # fmt: skip
    assert v.word == "supported" and v.order[0][0] == "cone"
    assert list(v.pairs["b"]) == ["cne", "ccga"] and set(v.pairs["threshold"]) == {0.05 / 3}
    assert list(v.baselines["b"]) == ["heuristic"] and v.baselines["t_significant"].all()
    assert v.sentence.startswith("supported: cone is significantly above cne (p = ")
    assert [(r.a, r.b) for r in v.family.itertuples()] == [("cone", "cne"), ("cone", "ccga"), ("cne", "ccga")]
    assert v.family["t_significant"].all() and set(v.family["threshold"]) == {0.05 / 3}  # the paper's whole table
    assert v.order[0][4] == pytest.approx(0.99975, abs=1e-4)  # KS p of cone's five values against a normal


def test_a_rival_significantly_above_cone_refutes_it():
    v = verdicts.judge(frame({"cne": [107, 120, 90, 130, 88], "cone": [12, 5, 20, 10, 13], "mesp": [8, 0, 20, 3, 10]}),
                       "cone")  # fmt: skip
    assert v.word == "refuted" and "significantly below cne" in v.sentence and "mesp" not in v.sentence
    assert v.seeds_needed is None


def test_overlapping_runs_are_undecided_with_the_seeds_a_decisive_run_needs():
    rng = np.random.default_rng(0)
    v = verdicts.judge(frame({"cone": list(rng.normal(50, 20, 5)), "cne": list(rng.normal(45, 20, 5))}), "cone")
    assert v.word == "undecided"
    d = float(v.pairs["cohens_d"].iloc[0])
    assert v.seeds_needed == verdicts.seeds_for_power(d, 0.05) > 5
    assert f"about {v.seeds_needed:.0f} seeds per method" in v.sentence


def test_a_difference_too_small_for_any_campaign_is_not_called_equal_means():
    """d = 0.03 (H1's training fitness, CONE vs CCGA) needs more than MAX_SEEDS seeds: the sentence says so, and
    keeps "equal means" for means that are equal (H1's held-out capture, all 0)."""
    tiny = verdicts.judge(frame({"cone": [10.0, 12, 8, 10.3], "ccga": [10.0, 12, 8, 10.2]}), "cone")
    assert tiny.word == "undecided" and 0 < abs(float(tiny.pairs["cohens_d"].iloc[0])) < 0.05
    assert "equal means" not in tiny.sentence
    assert tiny.sentence.endswith(f"no campaign decides it (over {verdicts.MAX_SEEDS:,} seeds per method at the "
                                  "measured effect sizes).")  # fmt: skip
    zero = verdicts.judge(frame({"cone": [0.0, 0, 0], "cne": [0.0, 0, 0], "ccga": [0.0, 1.6, 0]}), "cone")
    assert zero.sentence.endswith("no number of seeds decides it (equal means).")


def test_rivals_from_another_experiment_set_the_family():
    lab = frame({m: [10.0 + i for i in range(5)] for m in ("cne", "ccga", "mesp", "cone")})
    v = verdicts.judge(frame({"cone": [50.0, 52, 49, 51, 50]}), "cone", rivals=lab)
    assert list(v.pairs["b"]) == ["cne", "ccga", "mesp", "cone"] and set(v.pairs["threshold"]) == {0.05 / 4}
    assert v.word == "supported" and v.family.equals(v.pairs)  # the rivals' own family is their experiment's


def test_no_run_of_the_focus_yet_is_undecided_not_an_error():
    v = verdicts.judge(frame({"cne": [1.0, 2.0]}), "cone")
    assert v.word == "undecided" and "no complete run of cone yet" in v.sentence and v.pairs.empty
