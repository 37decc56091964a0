"""Verdicts: supported, refuted, comparable and undecided from the deciding tests, and the seeds a decisive
run would need; pairs detected from continued runs."""

import math

import numpy as np
import pandas as pd
import pytest

from cone_mj.analysis import pairing, verdicts


def frame(values: dict[str, list[float]], protocol: str = "lab") -> pd.DataFrame:
    rows = [
        {
            "method": m,
            "series": m,
            "complete": True,
            "protocol": protocol,
            "seed": i,
            "test_capture_fitness": v,
        }
        for m, vs in values.items()
        for i, v in enumerate(vs)
    ]
    return pd.DataFrame(rows)


@pytest.mark.parametrize(("d", "n"), [(1.0, 17), (0.5, 64), (0.8, 26)])
def test_seeds_for_power_match_the_textbook_table(d, n):
    assert verdicts.seeds_for_power(d, 0.05) == n  # Cohen (1988): two-sided alpha 0.05, power 0.8


def test_seeds_for_power_of_no_difference_and_of_no_estimate():
    assert math.isinf(verdicts.seeds_for_power(0.0, 0.05))
    assert math.isnan(verdicts.seeds_for_power(float("nan"), 0.05))
    assert verdicts.seeds_for_power(3.0, 0.05 / 6) < verdicts.seeds_for_power(1.0, 0.05 / 6)


def test_cone_far_above_every_rival_is_supported():
    v = verdicts.judge(
        frame(
            {
                "cone": [100, 102, 98, 101, 99],
                "cne": [10, 12, 8, 11, 9],
                "ccga": [20, 21, 19, 22, 18],
                "heuristic": [50, 51, 49, 52, 48],
            }
        ),
        "cone",
    )
    assert v.word == "supported" and v.order["series"].iloc[0] == "cone"
    assert list(v.pairs["b"]) == ["cne", "ccga"] and set(v.pairs["threshold"]) == {0.05 / 3}
    assert list(v.baselines["a"]) == ["cone", "cne", "ccga"] and set(v.baselines["b"]) == {"heuristic"}
    # every method x baseline
    assert v.baselines["significant"].all() and set(v.baselines["comparisons"]) == {3}
    assert v.sentence.startswith("supported: cone is significantly above cne (Welch p = ")
    assert [(r.a, r.b) for r in v.family.itertuples()] == [("cone", "cne"), ("cone", "ccga"), ("cne", "ccga")]
    # the paper's whole table
    assert v.family["t_significant"].all() and set(v.family["threshold"]) == {0.05 / 3}
    # the paper's KS p of cone's five values
    assert v.order["ks_p"].iloc[0] == pytest.approx(0.99975, abs=1e-4)
    assert v.order["iqm"].iloc[0] == 100.0 and v.order["iqm_low"].iloc[0] < 100 < v.order["iqm_high"].iloc[0]


def test_a_rival_significantly_above_cone_refutes_it():
    v = verdicts.judge(
        frame({"cne": [107, 120, 90, 130, 88], "cone": [12, 5, 20, 10, 13], "mesp": [8, 0, 20, 3, 10]}),
        "cone",
    )
    assert v.word == "refuted" and "significantly below cne" in v.sentence and "mesp" not in v.sentence
    assert v.seeds_needed is None


def test_overlapping_runs_are_undecided_with_the_seeds_a_decisive_run_needs():
    rng = np.random.default_rng(0)
    v = verdicts.judge(
        frame({"cone": list(rng.normal(50, 20, 5)), "cne": list(rng.normal(45, 20, 5))}), "cone"
    )
    assert v.word == "undecided"
    d = float(v.pairs["cohens_d"].iloc[0])
    assert v.seeds_needed == verdicts.seeds_for_power(d, 0.05) > 5
    assert f"about {v.seeds_needed:.0f} seeds per method" in v.sentence


def test_a_difference_too_small_for_any_campaign_is_not_called_equal_means():
    """d = 0.03 (H1's training fitness, CONE vs CCGA) needs more than MAX_SEEDS seeds: the sentence says so,
    and keeps "equal means" for means that are equal (H1's held-out capture, all 0)."""
    tiny = verdicts.judge(frame({"cone": [10.0, 12, 8, 10.3], "ccga": [10.0, 12, 8, 10.2]}), "cone")
    assert tiny.word == "undecided" and 0 < abs(float(tiny.pairs["cohens_d"].iloc[0])) < 0.05
    assert "equal means" not in tiny.sentence
    assert tiny.sentence.endswith(
        f"no campaign decides it (over {verdicts.MAX_SEEDS:,} seeds per method at the measured effect sizes)."
    )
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


def test_a_stated_family_sets_the_threshold_and_may_not_be_smaller_than_the_comparisons():
    data = frame(
        {"cone": [100, 102, 98, 101, 99], "cne": [10, 12, 8, 11, 9], "heuristic": [50, 51, 49, 52, 48]}
    )
    v = verdicts.judge(data, "cone", family={"methods": 6, "baselines": 8})
    assert set(v.pairs["threshold"]) == {0.05 / 6} and set(v.baselines["threshold"]) == {0.05 / 8}
    assert "(at 0.05/6 = 0.00833)" in v.sentence
    with pytest.raises(verdicts.FamilyError, match="family.baselines=1 is smaller than the 2 comparisons"):
        verdicts.judge(data, "cone", family={"methods": 6, "baselines": 1})


def test_equal_runs_within_the_margin_are_comparable_and_different_ones_are_not():
    rng = np.random.default_rng(3)
    same = frame({"cone": list(50 + rng.normal(0, 1, 8)), "cne": list(50 + rng.normal(0, 1, 8))})
    v = verdicts.judge(same, "cone", margin=5.0)
    assert (
        v.word == "comparable" and "equivalent within +-5: TOST p = " in v.sentence and v.seeds_needed is None
    )
    apart = frame({"cone": [10.0, 30, 20, 25], "cne": [15.0, 45, 18, 40]})
    w = verdicts.judge(apart, "cone", margin=5.0)
    assert w.word == "undecided" and "not equivalent within +-5" in w.sentence


def _continued_runs(tmp_path, n_seeds=3):
    """lab CONE at 50 generations and the same seeds continued to 150 (metrics.csv's first 50 rows equal, the
    wall times apart), as H3's CONE continues the lab comparison's."""
    rows = []
    for seed in range(n_seeds):
        gens = pd.DataFrame(
            {
                "generation": range(150),
                "best_fitness": np.arange(150) * (seed + 1.0),
                "seconds": np.random.default_rng(seed).uniform(20, 30, 150),
            }
        )
        for folder, n, value in (
            ("lab", 50, [12.75, 1.55, 21.1][seed]),
            ("h3", 150, [39.6, 45.6, 35.85][seed]),
        ):
            d = tmp_path / folder / f"cone_team2_seed{seed}"
            d.mkdir(parents=True)
            g = gens.head(n).assign(seconds=gens["seconds"].head(n) * (2 if folder == "lab" else 1))
            g.to_csv(d / "metrics.csv", index=False)
            rows.append(
                {
                    "method": "cone",
                    "series": "cone" if folder == "h3" else "cone [lab]",
                    "seed": seed,
                    "task_tag": "team2",
                    "protocol": "lab",
                    "population_size": 198,
                    "complete": True,
                    "path": str(d),
                    "test_capture_fitness": value,
                }
            )
    return pd.DataFrame(rows)


def test_runs_continued_from_others_are_detected_and_tested_paired(tmp_path):
    """H3: CONE at 150 continues lab CONE seeds 0-2, so CONE@150 vs CONE@50 is a paired t over 3 seeds (p =
    0.078), not the unpaired 0.0015."""
    runs = _continued_runs(tmp_path)
    h3, lab = runs[runs["series"] == "cone"], runs[runs["series"] == "cone [lab]"]
    v = verdicts.judge(h3, "cone", rivals=lab)
    row = v.pairs.iloc[0]
    assert (row["pairing"], row["n_pairs"], row["test"]) == ("continued", 3, "paired t (continued)")
    assert row["p"] == pytest.approx(0.0784, abs=1e-4) and not row["significant"]
    assert "paired t over 3 continued runs, p = 0.078" in v.sentence
    assert pairing.pair(h3, lab, "test_capture_fitness")[2] == "continued"
    (tmp_path / "h3" / "cone_team2_seed1" / "metrics.csv").write_text("generation,best_fitness\n0,99\n1,1\n")
    # same seeds and starts, not continued
    assert pairing.pair(h3, lab, "test_capture_fitness")[2] == "shared starts"
    other = lab.assign(method="mesp")
    assert pairing.pair(h3, other, "test_capture_fitness") is None  # another method: independent


def test_an_ablation_is_paired_with_its_method_by_seed(tmp_path):
    """CONE-3 and CONE-4 draw CONE's initial population and lifetimes from the seed (E3), so the same seeds
    pair (shared starts); an ablation of CONE and MESP stay independent."""
    lab = _continued_runs(tmp_path)
    lab = lab[lab["series"] == "cone [lab]"]
    ablation = lab.assign(method="cone-3", series="cone-3", test_capture_fitness=[1.0, 2.0, 4.0])
    assert pairing.base_method("cone-3") == "cone" and pairing.base_method("mesp") == "mesp"
    paired = pairing.pair(ablation, lab, "test_capture_fitness")
    assert paired[2] == "shared starts" and list(paired[0]) == [1.0, 2.0, 4.0]
    assert pairing.pair(ablation, lab.assign(method="mesp"), "test_capture_fitness") is None
    assert pairing.base_method("not-a-method") == "not-a-method"
