"""The statistics of the paper's Sect. 4.5 with scipy.stats, beside the tests that decide
(cone_mj.analysis.inference): fittest team per run; mean, sd and IQM [95 % CI] over runs; Shapiro-Wilk (and
the paper's KS); pairwise Welch's t (paired t for runs paired by construction) at a Bonferroni threshold, the
paper's Student t, Mann-Whitney U, Cohen's d and P(A > B) [95 % CI]."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
from scipy import stats

from cone_mj.analysis import inference, pairing
from cone_mj.analysis.discovery import natural

ALPHA = 0.05
# what "the fittest team of a run" is scored by: held-out capture fitness (the paper's measure) first
VALUES = ("test_capture_fitness", "best_fitness")
# the columns of a table of pairwise tests, after the data set's keys
# (t, t_p, t_significant: the paper's Student t; test, p, significant: what decides, Welch's or the paired t)
PAIR_COLUMNS = (
    "a",
    "b",
    "comparisons",
    "n_a",
    "n_b",
    "mean_a",
    "mean_b",
    "t",
    "t_p",
    "threshold",
    "t_significant",
    "u",
    "u_p",
    "u_significant",
    "cohens_d",
    "u_rule",
    "welch_t",
    "welch_p",
    "pairing",
    "n_pairs",
    "paired_t",
    "paired_p",
    "test",
    "p",
    "significant",
    "p_improvement",
    "p_improvement_low",
    "p_improvement_high",
)
# normal: Shapiro-Wilk p >= ALPHA; ks_*: the paper's test
DESCRIBE_COLUMNS = (
    "n",
    "mean",
    "sd",
    "iqm",
    "iqm_low",
    "iqm_high",
    "shapiro_w",
    "shapiro_p",
    "normal",
    "ks_statistic",
    "ks_p",
)


def fittest(runs: pd.DataFrame, value: str) -> pd.DataFrame:
    """One row per complete run with its fittest team's `value` (incomplete runs and missing values left
    out)."""
    done = runs[runs["complete"].astype(bool)] if "complete" in runs else runs
    if value not in done.columns:
        return done.iloc[0:0]
    return done[done[value].notna()]


def _groups(frame: pd.DataFrame, by) -> list:
    """(key tuple, rows) per group of `by`, in natural order (team2 before team10)."""
    groups = [
        ((k if isinstance(k, tuple) else (k,)), g)
        for k, g in frame.groupby(list(by), sort=False, dropna=False)
    ]
    return sorted(groups, key=lambda kg: [natural(v) for v in kg[0]])


def ks_normal(x: np.ndarray) -> tuple[float, float]:
    """KS test of x against a normal with x's mean and sd (NaN when n < 3 or sd = 0)."""
    if len(x) < 3 or np.std(x) == 0:
        return np.nan, np.nan
    res = stats.kstest(x, "norm", args=(float(np.mean(x)), float(np.std(x, ddof=1))))
    return float(res.statistic), float(res.pvalue)


def describe(runs: pd.DataFrame, value: str, by: list[str]) -> pd.DataFrame:
    """Per data set (a group of `by`): n, mean, sd (ddof 1), IQM [95 % CI] of `value` over runs, Shapiro-Wilk
    (`normal`) and the paper's KS."""
    rows = []
    for key, group in _groups(fittest(runs, value), by):
        x = group[value].to_numpy(dtype=float)
        d, p = ks_normal(x)
        w, pw = inference.shapiro(x)
        rows.append(
            {
                **dict(zip(by, key, strict=True)),
                "n": len(x),
                "mean": float(np.mean(x)),
                "sd": float(np.std(x, ddof=1)) if len(x) > 1 else np.nan,
                **dict(zip(("iqm", "iqm_low", "iqm_high"), inference.iqm_interval(x), strict=True)),
                "shapiro_w": w,
                "shapiro_p": pw,
                "normal": bool(pw >= ALPHA) if pw == pw else None,
                "ks_statistic": d,
                "ks_p": p,
            }
        )
    return pd.DataFrame(rows, columns=[*by, *DESCRIBE_COLUMNS])


def cohens_d(a, b) -> float:
    """Cohen's d: (mean a - mean b) / pooled sd; 0 for two identical constant samples, NaN when undefined."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return np.nan
    pooled = np.sqrt(
        ((len(a) - 1) * np.var(a, ddof=1) + (len(b) - 1) * np.var(b, ddof=1)) / (len(a) + len(b) - 2)
    )
    diff = float(np.mean(a) - np.mean(b))
    if pooled == 0:
        return 0.0 if diff == 0 else float(np.sign(diff) * np.inf)
    return diff / float(pooled)


def pair_test(a, b, threshold: float, paired: tuple | None = None) -> dict:
    """Every test of two samples at a p threshold; `paired` = (a, b matched, how) from pairing.pair makes the
    paired t decide, else Welch's t does."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    out = {
        "n_a": len(a),
        "n_b": len(b),
        "mean_a": float(np.mean(a)) if len(a) else np.nan,
        "mean_b": float(np.mean(b)) if len(b) else np.nan,
        "t": np.nan,
        "t_p": np.nan,
        "u": np.nan,
        "u_p": np.nan,
        "u_rule": "",
        "cohens_d": cohens_d(a, b),
        "threshold": threshold,
        "welch_t": np.nan,
        "welch_p": np.nan,
        "pairing": "",
        "n_pairs": 0,
        "paired_t": np.nan,
        "paired_p": np.nan,
    }
    if len(a) >= 2 and len(b) >= 2:
        out["t"], out["t_p"] = inference.student(a, b)  # the paper's
        out["welch_t"], out["welch_p"] = inference.welch(a, b)
        out["u"], out["u_p"], out["u_rule"] = inference.mann_whitney(a, b)
    if paired is not None:
        out["pairing"], out["n_pairs"] = paired[2], len(paired[0])
        out["paired_t"], out["paired_p"] = inference.paired_t(paired[0], paired[1])
    out["test"] = f"paired t ({out['pairing']})" if paired is not None else "welch"
    out["p"] = out["paired_p"] if paired is not None else out["welch_p"]
    pi = inference.improvement_interval(a, b)
    out.update(p_improvement=pi[0], p_improvement_low=pi[1], p_improvement_high=pi[2])
    out["t_significant"] = bool(out["t_p"] < threshold)
    out["u_significant"] = bool(out["u_p"] < threshold)
    out["significant"] = bool(out["p"] < threshold)
    return out


def compare(
    runs: pd.DataFrame,
    value: str,
    group: str = "method",
    within: list[str] = ("task_tag",),
    alpha: float = ALPHA,
    order: list | None = None,
) -> pd.DataFrame:
    """Pairwise tests between the values of `group` inside each data set of `within` (e.g. the methods per
    team type), Bonferroni: the threshold is alpha / the number of pairs compared in that data set; runs
    paired by construction (pairing.pair) are tested paired."""
    rows = []
    data = fittest(runs, value)
    for key, block in _groups(data, within):
        present = list(dict.fromkeys(block[group]))
        if order is not None:
            present = [g for g in order if g in present] + [g for g in present if g not in order]
        pairs = list(itertools.combinations(present, 2))
        for a, b in pairs:
            ra, rb = block[block[group] == a], block[block[group] == b]
            rows.append(
                {
                    **dict(zip(within, key, strict=True)),
                    "a": a,
                    "b": b,
                    "comparisons": len(pairs),
                    **pair_test(
                        ra[value].to_numpy(float),
                        rb[value].to_numpy(float),
                        alpha / len(pairs),
                        pairing.pair(ra, rb, value),
                    ),
                }
            )
    return pd.DataFrame(rows, columns=[*within, *PAIR_COLUMNS])
