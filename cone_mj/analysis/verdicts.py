"""A hypothesis' verdict from its runs: is the focus method (CONE) above every rival, with the paper's tests?

supported: the focus method's mean is above every rival's and each t-test is significant at the Bonferroni
threshold; refuted: some rival is significantly above it; undecided: neither. An undecided verdict says how many
seeds per method a decisive run would need (a two-sided t-test at the threshold with 80 % power, for the
measured Cohen's d of the closest undecided pair).
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pandas as pd
from scipy import stats as sps

from cone_mj.analysis import stats
from cone_mj.analysis.baselines import BASELINES
from cone_mj.analysis.series import name_of

POWER = 0.8
MAX_SEEDS = 10_000  # beyond this a difference is treated as none a campaign could show


@dataclasses.dataclass
class Verdict:
    word: str  # supported | refuted | undecided
    order: list[tuple[str, float, float, int, float]]  # (series, mean, sd, n, KS p against a normal), best first
    pairs: pd.DataFrame  # the focus method against each rival (stats.PAIR_COLUMNS)
    family: pd.DataFrame  # every pair of the family the threshold divides by (the paper's table of tests)
    baselines: pd.DataFrame  # the focus method against each baseline
    seeds_needed: float | None  # per method, for a decisive run (undecided only); inf: equal means or over MAX_SEEDS
    sentence: str


def seeds_for_power(d: float, threshold: float, power: float = POWER) -> float:
    """Seeds per group for a two-sided two-sample t-test at `threshold` to detect |d| with `power` (inf if d = 0 or
    if more than MAX_SEEDS would be needed)."""
    d = abs(float(d))
    if math.isnan(d):  # fewer than two runs in a group: no estimate
        return math.nan
    if not d or math.isinf(d):
        return math.inf if not d else 2.0
    for n in range(2, MAX_SEEDS + 1):
        df, nc = 2 * n - 2, d * math.sqrt(n / 2)
        crit = sps.t.ppf(1 - threshold / 2, df)
        if sps.nct.sf(crit, df, nc) + sps.nct.cdf(-crit, df, nc) >= power:
            return float(n)
    return math.inf


def _is_baseline(series: str) -> bool:
    return name_of(series) in BASELINES


def _values(frame: pd.DataFrame, value: str) -> dict[str, np.ndarray]:
    data = stats.fittest(frame, value)
    return {s: g[value].to_numpy(float) for s, g in data.groupby("series", sort=False)}


def judge(runs: pd.DataFrame, focus: str, value: str = "test_capture_fitness", rivals: pd.DataFrame | None = None,
          alpha: float = stats.ALPHA) -> Verdict:  # fmt: skip
    """The verdict on `focus` (a series of runs["series"]) in `runs` (the experiment's runs and baselines).

    Without `rivals`, every method of `runs` is a rival and the threshold is alpha over all pairs of its methods
    (the paper's family); with `rivals` (another experiment's runs), each of their methods is one, alpha over them.
    """
    own = _values(runs, value)
    if focus not in own:  # a campaign half done: nothing to judge yet
        empty = pd.DataFrame(columns=list(stats.PAIR_COLUMNS))
        return Verdict("undecided", [], empty, empty, empty, None,
                       f"undecided: no complete run of {focus} yet (the runs hold {', '.join(own) or 'none'}).")
    methods = [s for s in own if not _is_baseline(s)]
    if rivals is None:
        others = {s: v for s, v in own.items() if s in methods and s != focus}
        family = len(list(itertools.combinations(methods, 2)))
    else:
        others = {s: v for s, v in _values(rivals, value).items() if not _is_baseline(s)}
        family = len(others)
    threshold = alpha / max(family, 1)
    pairs = pd.DataFrame([{"a": focus, "b": s, "comparisons": family, **stats.pair_test(own[focus], v, threshold)}
                          for s, v in others.items()], columns=list(stats.PAIR_COLUMNS))  # fmt: skip
    if rivals is None:  # the rest of the family: the rivals among themselves
        rest = [{"a": a, "b": b, "comparisons": family, **stats.pair_test(own[a], own[b], threshold)}
                for a, b in itertools.combinations([m for m in methods if m != focus], 2)]  # fmt: skip
        family_ = pd.concat([pairs, pd.DataFrame(rest, columns=list(stats.PAIR_COLUMNS))], ignore_index=True)
    else:
        family_ = pairs
    base = {s: v for s, v in own.items() if _is_baseline(s)}
    baselines = pd.DataFrame([{"a": focus, "b": s, "comparisons": len(base),
                               **stats.pair_test(own[focus], v, alpha / len(base))} for s, v in base.items()],
                             columns=list(stats.PAIR_COLUMNS))  # fmt: skip
    above = (pairs["mean_a"] > pairs["mean_b"]) & pairs["t_significant"]
    below = (pairs["mean_a"] < pairs["mean_b"]) & pairs["t_significant"]
    everyone = {focus: own[focus], **others, **base}
    order = sorted(((s, float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else math.nan, len(v),
                     stats.ks_normal(v)[1]) for s, v in everyone.items()), key=lambda r: -r[1])  # fmt: skip
    needed, equal = None, False
    if pairs.empty:
        word, why = "undecided", "there is no rival to compare with"
    elif below.any():
        word = "refuted"
        why = "significantly below " + ", ".join(_p(r) for r in pairs[below].itertuples())
    elif above.all():
        word, why = "supported", "significantly above " + ", ".join(_p(r) for r in pairs.itertuples())
    else:
        word = "undecided"
        open_ = pairs[~above]
        needs = [seeds_for_power(d, threshold) for d in open_["cohens_d"]]
        needed = math.nan if any(math.isnan(n) for n in needs) else max(needs)
        equal = any(d == 0 for d in open_["cohens_d"])  # inf from equal means, not from a d too small to show
        why = "not significantly different from " + ", ".join(_p(r) for r in open_.itertuples())
    sentence = f"{word}: {focus} is {why} (t-test at {threshold:.3g}, {family} comparisons)"
    if needed is not None:
        sentence += ("; too few runs to estimate what would decide it" if math.isnan(needed) else
                     "; no number of seeds decides it (equal means)" if math.isinf(needed) and equal else
                     f"; no campaign decides it (over {MAX_SEEDS:,} seeds per method at the measured effect sizes)"
                     if math.isinf(needed) else
                     f"; a decisive run needs about {needed:.0f} seeds per method at the measured effect sizes")  # fmt: skip
    return Verdict(word, order, pairs, family_, baselines, needed, sentence + ".")


def _p(row) -> str:
    if row.t_p != row.t_p:  # fewer than two runs on a side
        return f"{row.b} (n = {row.n_a} and {row.n_b}: too few runs to test)"
    return f"{row.b} (p = {row.t_p:.2g}, d = {row.cohens_d:.2f})"


__all__ = ["POWER", "Verdict", "judge", "seeds_for_power"]
