"""A hypothesis' verdict from its runs: is the focus method (CONE) above every rival?

supported: the focus method's mean is above every rival's, each difference significant at the family's
Bonferroni threshold (Welch's t, or the paired t for runs paired by construction); refuted: some rival is
significantly above it; comparable: neither, and each rival it is not significantly above is equivalent to it
within the campaign's margin (two one-sided tests at the same threshold); undecided: none of these. An
undecided verdict says how many seeds per method a decisive run would need (a two-sided t-test at the
threshold with 80 % power, for the measured Cohen's d of the closest undecided pair).
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pandas as pd
from scipy import stats as sps

from cone_mj.analysis import inference, pairing, stats
from cone_mj.analysis.baselines import BASELINES
from cone_mj.analysis.series import name_of

POWER = 0.8
MAX_SEEDS = 10_000  # beyond this a difference is treated as none a campaign could show
PAIR_COLUMNS = (*stats.PAIR_COLUMNS, "margin", "tost_p", "equivalent")  # TOST: |mean a - mean b| < margin
ORDER_COLUMNS = ("series", "mean", "sd", "n", "iqm", "iqm_low", "iqm_high", "shapiro_p", "ks_p")


class FamilyError(ValueError):
    """A stated Bonferroni family smaller than the comparisons a verdict makes (one line)."""


@dataclasses.dataclass
class Verdict:
    word: str  # supported | refuted | comparable | undecided
    order: pd.DataFrame  # ORDER_COLUMNS per series, best mean first
    pairs: pd.DataFrame  # the focus method against each rival (PAIR_COLUMNS)
    family: pd.DataFrame  # every pair of the family the threshold divides by (the paper's table of tests)
    baselines: pd.DataFrame  # each of the experiment's methods against each baseline
    # per method, for a decisive run (undecided only); inf: equal means or over MAX_SEEDS
    seeds_needed: float | None
    sentence: str


def seeds_for_power(d: float, threshold: float, power: float = POWER) -> float:
    """Seeds per group for a two-sided two-sample t-test at `threshold` to detect |d| with `power` (inf if d =
    0 or if more than MAX_SEEDS would be needed)."""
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


def _rows(frame: pd.DataFrame, value: str) -> dict[str, pd.DataFrame]:
    data = stats.fittest(frame, value)
    return {s: g for s, g in data.groupby("series", sort=False)}


def _test(ra: pd.DataFrame, rb: pd.DataFrame, value: str, threshold: float, margin: float | None) -> dict:
    """stats.pair_test of two series' runs (paired where they are by construction) and TOST at the margin."""
    xa, xb = ra[value].to_numpy(float), rb[value].to_numpy(float)
    paired = pairing.pair(ra, rb, value)
    out = stats.pair_test(xa, xb, threshold, paired)
    tost = math.nan if margin is None else inference.tost(xa, xb, margin, paired[:2] if paired else None)
    return {**out, "margin": margin, "tost_p": tost, "equivalent": bool(tost < threshold)}


def _family(stated: dict | None, question: str, made: int) -> int:
    """The comparisons a question's threshold divides alpha by: the stated family (at least those made), or
    those made."""
    if stated is None or stated.get(question) is None:
        return max(made, 1)
    if int(stated[question]) < made:
        raise FamilyError(
            f"family.{question}={stated[question]} is smaller than the {made} comparisons the verdict makes"
        )
    return int(stated[question])


def _table(rows: list[dict]) -> pd.DataFrame:
    return pd.DataFrame(rows, columns=list(PAIR_COLUMNS))


def judge(
    runs: pd.DataFrame,
    focus: str,
    value: str = "test_capture_fitness",
    rivals: pd.DataFrame | None = None,
    alpha: float = stats.ALPHA,
    family: dict | None = None,
    margin: float | None = None,
) -> Verdict:
    """The verdict on `focus` (a series of runs["series"]) in `runs` (the experiment's runs and baselines).

    Without `rivals`, every method of `runs` is a rival and the family is all pairs of its methods (the
    paper's); with `rivals` (another experiment's runs), each of their methods is one. `family` ({methods,
    baselines}: the comparisons each question's threshold divides alpha by) overrides those counts; `margin`
    is the TOST's.
    """
    own = _rows(runs, value)
    if focus not in own:  # a campaign half done: nothing to judge yet
        empty = _table([])
        return Verdict(
            "undecided",
            pd.DataFrame(columns=list(ORDER_COLUMNS)),
            empty,
            empty,
            empty,
            None,
            f"undecided: no complete run of {focus} yet (the runs hold {', '.join(own) or 'none'}).",
        )
    methods = [s for s in own if not _is_baseline(s)]
    if rivals is None:
        others = {s: v for s, v in own.items() if s in methods and s != focus}
        combos = list(itertools.combinations(methods, 2))
    else:
        others = {s: v for s, v in _rows(rivals, value).items() if not _is_baseline(s)}
        combos = [(focus, s) for s in others]
    size = _family(family, "methods", len(combos))
    threshold = alpha / size
    pairs = _table(
        [
            {"a": focus, "b": s, "comparisons": size, **_test(own[focus], v, value, threshold, margin)}
            for s, v in others.items()
        ]
    )
    # the rest of the family: the rivals among themselves
    rest = [
        {"a": a, "b": b, "comparisons": size, **_test(own[a], own[b], value, threshold, margin)}
        for a, b in combos
        if focus not in (a, b)
    ]
    family_ = pd.concat([pairs, _table(rest)], ignore_index=True) if rest else pairs
    base = {s: v for s, v in own.items() if _is_baseline(s)}
    against = [(m, s) for m in methods for s in base]
    bsize = _family(family, "baselines", len(against)) if against else 0
    baselines = _table(
        [
            {"a": m, "b": s, "comparisons": bsize, **_test(own[m], v, value, alpha / bsize, margin)}
            for m, s in against
            for v in [base[s]]
        ]
    )
    everyone = {focus: own[focus], **others, **base}
    order = pd.DataFrame(
        [_describe(s, g[value].to_numpy(float)) for s, g in everyone.items()], columns=list(ORDER_COLUMNS)
    ).sort_values("mean", ascending=False, kind="stable")
    word, needed, why = _word(pairs, threshold)
    sentence = f"{word}: {focus} is {why} (at {alpha:g}/{size} = {threshold:.3g})"
    if needed is not None:
        equal = any(d == 0 for d in pairs.loc[~pairs["significant"], "cohens_d"])  # inf from equal means
        sentence += (
            "; too few runs to estimate what would decide it"
            if math.isnan(needed)
            else "; no number of seeds decides it (equal means)"
            if math.isinf(needed) and equal
            else f"; no campaign decides it (over {MAX_SEEDS:,} seeds per method at the measured effect "
            "sizes)"
            if math.isinf(needed)
            else f"; a decisive run needs about {needed:.0f} seeds per method at the measured effect sizes"
        )
    return Verdict(word, order.reset_index(drop=True), pairs, family_, baselines, needed, sentence + ".")


def _describe(series: str, x) -> dict:
    iqm = inference.iqm_interval(x)
    return {
        "series": series,
        "mean": float(np.mean(x)),
        "sd": float(np.std(x, ddof=1)) if len(x) > 1 else math.nan,
        "n": len(x),
        "iqm": iqm[0],
        "iqm_low": iqm[1],
        "iqm_high": iqm[2],
        "shapiro_p": inference.shapiro(x)[1],
        "ks_p": stats.ks_normal(x)[1],
    }


def _word(pairs: pd.DataFrame, threshold: float) -> tuple[str, float | None, str]:
    """The verdict's word, the seeds a decisive run needs (undecided only) and why, from the focus's pairs."""
    above = (pairs["mean_a"] > pairs["mean_b"]) & pairs["significant"]
    below = (pairs["mean_a"] < pairs["mean_b"]) & pairs["significant"]
    if pairs.empty:
        return "undecided", None, "without a rival to compare with"
    if below.any():
        return "refuted", None, "significantly below " + ", ".join(_p(r) for r in pairs[below].itertuples())
    if above.all():
        return "supported", None, "significantly above " + ", ".join(_p(r) for r in pairs.itertuples())
    open_ = pairs[~above]
    if open_["equivalent"].all():
        return "comparable", None, "equivalent to " + ", ".join(_p(r, tost=True) for r in open_.itertuples())
    needs = [seeds_for_power(d, threshold) for d in open_["cohens_d"]]
    needed = math.nan if any(math.isnan(n) for n in needs) else max(needs)
    return (
        "undecided",
        needed,
        "not significantly different from " + ", ".join(_p(r, tost=True) for r in open_.itertuples()),
    )


def _p(row, tost: bool = False) -> str:
    """A pair in a verdict's sentence: its deciding test's p and d, and the TOST's when `tost`."""
    if row.p != row.p and not (tost and row.tost_p == row.tost_p):
        if min(row.n_a, row.n_b) < 2:
            return f"{row.b} (n = {row.n_a} and {row.n_b}: too few runs to test)"
        return f"{row.b} (two different constants: no t-test, d = {row.cohens_d:.2f})"
    test = "Welch" if row.test == "welch" else f"paired t over {row.n_pairs} {row.pairing} runs,"
    out = f"{row.b} ({test} p = {row.p:.2g}, d = {row.cohens_d:.2f}"
    if tost and row.tost_p == row.tost_p:
        out += (
            f"; {'' if row.equivalent else 'not '}equivalent within +-{row.margin:g}: TOST p = "
            f"{row.tost_p:.2g}"
        )
    return out + ")"


__all__ = ["ORDER_COLUMNS", "PAIR_COLUMNS", "POWER", "FamilyError", "Verdict", "judge", "seeds_for_power"]
