"""The tests that decide (SPEC §12, docs/experiments.md "Statistics"): Shapiro-Wilk, Welch's and the
paired t, Mann-Whitney U by one rule, TOST equivalence, and rliable's IQM and P(A > B) with stratified
bootstrap intervals."""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import stats

RESAMPLES = 10_000  # bootstrap resamples (percentile intervals, rliable's default method)
PERMUTATIONS = (
    100_000  # Mann-Whitney U with ties: every permutation when there are at most this many, else these
)
SEED = 0  # the bootstrap's and the permutations' stream: a report repeats to the last digit
CONFIDENCE = 0.95


def _constant(x) -> bool:
    return len(x) == 0 or bool(np.ptp(x) == 0)


def shapiro(x) -> tuple[float, float]:
    """Shapiro-Wilk W and p (NaN below 3 values or for a constant)."""
    x = np.asarray(x, float)
    if len(x) < 3 or _constant(x):
        return math.nan, math.nan
    res = stats.shapiro(x)
    return float(res.statistic), float(res.pvalue)


def _t(a, b, test) -> tuple[float, float]:
    """A t-test's statistic and p; 0 and 1 for two equal constants, NaN for two different ones."""
    if _constant(a) and _constant(b):
        return (0.0, 1.0) if a[0] == b[0] else (math.nan, math.nan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        res = test(a, b)
    return float(res.statistic), float(res.pvalue)


def student(a, b) -> tuple[float, float]:
    """The paper's Student t (pooled variance), two-sided; NaN with fewer than two values on a side."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return math.nan, math.nan
    return _t(a, b, stats.ttest_ind)


def welch(a, b) -> tuple[float, float]:
    """Welch's t (unequal variances), two-sided; NaN with fewer than two values on a side."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return math.nan, math.nan
    return _t(a, b, lambda x, y: stats.ttest_ind(x, y, equal_var=False))


def paired_t(a, b) -> tuple[float, float]:
    """The paired t of matched values (a[i] with b[i]), two-sided; NaN below two pairs."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2:
        return math.nan, math.nan
    d = a - b
    return _t(d, np.zeros_like(d), lambda x, _: stats.ttest_1samp(x, 0.0))


def mann_whitney(a, b) -> tuple[float, float, str]:
    """U of a, two-sided p and the rule used: `exact` without ties, `permutation` with ties (every permutation
    of the pooled values when there are at most PERMUTATIONS, else that many drawn from SEED); p = 1 when all
    tie."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 1 or len(b) < 1:
        return math.nan, math.nan, ""
    pooled = np.concatenate([a, b])
    if len(np.unique(pooled)) == len(pooled):
        res = stats.mannwhitneyu(a, b, alternative="two-sided", method="exact")
        return float(res.statistic), float(res.pvalue), "exact"
    u = float(stats.mannwhitneyu(a, b, method="asymptotic").statistic)
    if _constant(pooled):
        return u, 1.0, "permutation"
    method = stats.PermutationMethod(n_resamples=PERMUTATIONS, rng=np.random.default_rng(SEED))
    res = stats.mannwhitneyu(a, b, alternative="two-sided", method=method)
    return u, float(min(res.pvalue, 1.0)), "permutation"


def tost(a, b, margin: float, pairs: tuple | None = None) -> float:
    """Two one-sided Welch t-tests (paired t on `pairs` = (a, b) matched) that |mean a - mean b| < margin: the
    larger one-sided p. Two constants: 0 when their difference is inside the margin, else 1."""
    if pairs is not None:
        a, b = np.asarray(pairs[0], float) - np.asarray(pairs[1], float), None
    else:
        a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or (b is not None and len(b) < 2) or not margin > 0:
        return math.nan
    if _constant(a) and (b is None or _constant(b)):
        return 0.0 if abs(a[0] - (0.0 if b is None else b[0])) < margin else 1.0

    def one(shift, side):
        if b is None:
            return stats.ttest_1samp(a + shift, 0.0, alternative=side).pvalue
        return stats.ttest_ind(a + shift, b, equal_var=False, alternative=side).pvalue

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return float(max(one(margin, "greater"), one(-margin, "less")))


def iqm(*strata, axis=-1):
    """The interquartile mean (scipy's trim_mean cutting 25 % off each end) of the strata pooled."""
    return stats.trim_mean(np.concatenate(strata, axis=axis), 0.25, axis=axis)


def _interval(data, statistic) -> tuple[float, float]:
    """The percentile bootstrap interval, each sample (stratum) resampled on its own (stratified)."""
    if any(len(s) < 2 for s in data):
        return math.nan, math.nan
    if all(_constant(s) for s in data):
        v = float(statistic(*data, axis=-1))
        return v, v
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a degenerate resample (all one value) is fine for percentiles
        res = stats.bootstrap(
            data,
            statistic,
            n_resamples=RESAMPLES,
            vectorized=True,
            method="percentile",
            confidence_level=CONFIDENCE,
            rng=np.random.default_rng(SEED),
        )
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def iqm_interval(*strata) -> tuple[float, float, float]:
    """IQM of the runs (each argument one stratum, e.g. a task) and its 95 % stratified bootstrap interval."""
    strata = tuple(np.asarray(s, float) for s in strata)
    if not strata or sum(len(s) for s in strata) == 0:
        return math.nan, math.nan, math.nan
    return (float(iqm(*strata)), *_interval(strata, iqm))


def improvement(a, b, axis=-1):
    """P(A > B): the chance that a run of a scores above a run of b, ties counting half (U / (n_a n_b))."""
    a, b = np.expand_dims(a, -1), np.expand_dims(b, -2)
    return (a > b).mean(axis=(-2, -1)) + 0.5 * (a == b).mean(axis=(-2, -1))


def improvement_interval(a, b) -> tuple[float, float, float]:
    """P(A > B) and its 95 % bootstrap interval, a's and b's runs resampled apart (rliable's convention)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) == 0 or len(b) == 0:
        return math.nan, math.nan, math.nan
    return (float(improvement(a, b)), *_interval((a, b), improvement))
