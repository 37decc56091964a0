"""The statistics of the paper's Sect. 4.5 with scipy.stats: fittest team per run, mean and sd over runs,
KS normality per data set, pairwise independent t-tests at a Bonferroni threshold (0.05 / comparisons),
Mann-Whitney U as a non-parametric check and Cohen's d as the effect size."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pandas as pd
from scipy import stats

from cone_mj.analysis.results import natural

ALPHA = 0.05
# what "the fittest team of a run" is scored by: held-out capture fitness (the paper's measure) first
VALUES = ("test_capture_fitness", "best_fitness")
# the columns of a table of pairwise tests, after the data set's keys
PAIR_COLUMNS = ("a", "b", "comparisons", "n_a", "n_b", "mean_a", "mean_b", "t", "t_p", "threshold", "t_significant",
                "u", "u_p", "u_significant", "cohens_d")  # fmt: skip


def fittest(runs: pd.DataFrame, value: str) -> pd.DataFrame:
    """One row per complete run with its fittest team's `value` (incomplete runs and missing values left out)."""
    done = runs[runs["complete"].astype(bool)] if "complete" in runs else runs
    if value not in done.columns:
        return done.iloc[0:0]
    return done[done[value].notna()]


def _groups(frame: pd.DataFrame, by) -> list:
    """(key tuple, rows) per group of `by`, in natural order (team2 before team10)."""
    groups = [((k if isinstance(k, tuple) else (k,)), g) for k, g in frame.groupby(list(by), sort=False, dropna=False)]
    return sorted(groups, key=lambda kg: [natural(v) for v in kg[0]])


def ks_normal(x: np.ndarray) -> tuple[float, float]:
    """KS test of x against a normal with x's mean and sd (NaN when n < 3 or sd = 0)."""
    if len(x) < 3 or np.std(x) == 0:
        return np.nan, np.nan
    res = stats.kstest(x, "norm", args=(float(np.mean(x)), float(np.std(x, ddof=1))))
    return float(res.statistic), float(res.pvalue)


def describe(runs: pd.DataFrame, value: str, by: list[str]) -> pd.DataFrame:
    """Per data set (a group of `by`): n, mean, sd (ddof 1) of `value` over runs, KS statistic and p."""
    rows = []
    for key, group in _groups(fittest(runs, value), by):
        x = group[value].to_numpy(dtype=float)
        d, p = ks_normal(x)
        rows.append({**dict(zip(by, key, strict=True)), "n": len(x), "mean": float(np.mean(x)),
                     "sd": float(np.std(x, ddof=1)) if len(x) > 1 else np.nan,
                     "ks_statistic": d, "ks_p": p, "normal": bool(p >= ALPHA) if p == p else None})  # fmt: skip
    return pd.DataFrame(rows, columns=[*by, "n", "mean", "sd", "ks_statistic", "ks_p", "normal"])


def cohens_d(a, b) -> float:
    """Cohen's d: (mean a - mean b) / pooled sd; 0 for two identical constant samples, NaN when undefined."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return np.nan
    pooled = np.sqrt(((len(a) - 1) * np.var(a, ddof=1) + (len(b) - 1) * np.var(b, ddof=1)) / (len(a) + len(b) - 2))
    diff = float(np.mean(a) - np.mean(b))
    if pooled == 0:
        return 0.0 if diff == 0 else float(np.sign(diff) * np.inf)
    return diff / float(pooled)


def pair_test(a, b, threshold: float) -> dict:
    """Independent t-test, Mann-Whitney U (two-sided) and Cohen's d of two samples at a p threshold."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    out = {"n_a": len(a), "n_b": len(b), "mean_a": float(np.mean(a)) if len(a) else np.nan,
           "mean_b": float(np.mean(b)) if len(b) else np.nan, "t": np.nan, "t_p": np.nan,
           "u": np.nan, "u_p": np.nan, "cohens_d": cohens_d(a, b), "threshold": threshold}  # fmt: skip
    if len(a) >= 2 and len(b) >= 2:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            if np.ptp(a) == 0 and np.ptp(b) == 0 and a[0] == b[0]:  # identical constants: no difference at all
                out["t"], out["t_p"] = 0.0, 1.0
            else:
                res = stats.ttest_ind(a, b)
                out["t"], out["t_p"] = float(res.statistic), float(res.pvalue)
            res = stats.mannwhitneyu(a, b, alternative="two-sided")
            out["u"], out["u_p"] = float(res.statistic), float(res.pvalue)
    out["t_significant"] = bool(out["t_p"] < threshold)
    out["u_significant"] = bool(out["u_p"] < threshold)
    return out


def compare(runs: pd.DataFrame, value: str, group: str = "method", within: list[str] = ("task_tag",),
            alpha: float = ALPHA, order: list | None = None) -> pd.DataFrame:  # fmt: skip
    """Pairwise tests between the values of `group` inside each data set of `within` (e.g. the methods per
    team type), Bonferroni: the threshold is alpha / the number of pairs compared in that data set."""
    rows = []
    data = fittest(runs, value)
    for key, block in _groups(data, within):
        present = list(dict.fromkeys(block[group]))
        if order is not None:
            present = [g for g in order if g in present] + [g for g in present if g not in order]
        pairs = list(itertools.combinations(present, 2))
        for a, b in pairs:
            xa = block.loc[block[group] == a, value].to_numpy(float)
            xb = block.loc[block[group] == b, value].to_numpy(float)
            rows.append({**dict(zip(within, key, strict=True)), "a": a, "b": b, "comparisons": len(pairs),
                         **pair_test(xa, xb, alpha / len(pairs))})  # fmt: skip
    return pd.DataFrame(rows, columns=[*within, *PAIR_COLUMNS])
