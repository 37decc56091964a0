"""The learning curves' band over seeds: a confidence interval of the mean that stays within the runs' values."""

import numpy as np
import pandas as pd

from cone_mj.analysis.figures import band


def frame(values_by_generation):
    return pd.DataFrame([{"generation": g, "seed": s, "v": v}
                         for g, vs in enumerate(values_by_generation) for s, v in enumerate(vs)])


def test_band_contains_the_mean_and_stays_within_the_values():
    data = [[0.0, 0.0, 12.0], [0.0, 3.0, 5.0, 40.0, 1.0], [2.0, 2.0, 2.0]]
    b = band(frame(data), "v")
    for g, vs in enumerate(data):
        assert min(vs) <= b.loc[g, "low"] <= np.mean(vs) <= b.loc[g, "high"] <= max(vs)
    assert b.loc[0, "low"] >= 0  # a t interval would read below 0 here (mean 4, sd 6.9, n 3)
    assert b.loc[2, "low"] == b.loc[2, "high"] == 2.0


def test_one_run_has_no_band_and_the_band_is_reproducible():
    b = band(frame([[1.0], [2.0, 4.0]]), "v")
    assert np.isnan(b.loc[0, "low"]) and b.loc[0, "mean"] == 1.0
    again = band(frame([[1.0], [2.0, 4.0]]), "v")
    pd.testing.assert_frame_equal(b, again)
