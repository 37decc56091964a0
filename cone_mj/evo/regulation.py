"""CONE's regulation of recombination between populations (Nitschke, Schut & Eiben 2012, Sects. 2.3-2.4).

SDM: which population pairs are behaviourally similar; GDM: which of their
sub-populations are genetically similar (greedy matching by ascending distance);
and the adaptation of the thresholds GST and SST. Pure functions on plain
arrays, so each rule can be checked on hand-built inputs.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np


def sdm_candidates(S, labels, specialized, sst: float) -> list[tuple[int, int]]:
    """Population pairs (i, j), i < j, whose fittest controllers are both specialized,
    carry the same specialization label and differ in S by less than SST."""
    S, n = np.asarray(S, dtype=float), len(S)
    return [
        (i, j)
        for i, j in combinations(range(n), 2)
        if specialized[i] and specialized[j] and labels[i] == labels[j] and abs(S[i] - S[j]) < sst
    ]


def all_pairs(n: int) -> list[tuple[int, int]]:
    """Every population pair (CONE-2: no SDM)."""
    return list(combinations(range(n), 2))


def elite_portions(genomes: np.ndarray, fitness: np.ndarray, n_elite: int) -> np.ndarray:
    """The elite genotypes of every sub-population, fittest first: (n, u, m, L) -> (n, u, E, L)."""
    order = np.argsort(-np.nan_to_num(fitness, nan=-np.inf), axis=-1, kind="stable")[..., :n_elite]
    return np.take_along_axis(genomes, order[..., None], axis=2)


def subpopulation_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The paper's average weight difference between sub-populations (Sects. 2.3.1, 3.3.7.4): the mean,
    over every pair of elite genotypes (one from each), of their mean absolute gene difference.

    a (..., E, L) and b (..., E', L) broadcast over the leading axes; genes keep their own scale
    (no division by the gene range), so two independent U[0, 1] populations lie about 1/3 apart.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.abs(a[..., :, None, :] - b[..., None, :, :]).mean(axis=(-3, -2, -1))


def centroid_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The other reading of the paper's average weight difference: the mean absolute gene difference between
    the two sub-populations' mean (elite) genotypes; 0 for two copies of one sub-population and near 0 for
    sub-populations drawn from one distribution, growing as they diverge. Shapes as
    `subpopulation_distance`."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.abs(a.mean(axis=-2) - b.mean(axis=-2)).mean(axis=-1)


GDM = {"pairwise": subpopulation_distance, "centroid": centroid_distance}  # CONEParams.gdm -> distance


def candidate_distances(
    elites: np.ndarray, pop_pairs, gdm: str = "pairwise"
) -> list[tuple[float, int, int, int, int]]:
    """(distance, i, a, j, b) of every sub-population pair (i, a) x (j, b) of the candidate population pairs,
    by the genotype distance `gdm` (a key of GDM)."""
    distance, edges = GDM[gdm], []
    for i, j in pop_pairs:
        d = distance(elites[i][:, None], elites[j][None, :])  # (u, u)
        u = d.shape[0]
        edges += [(float(d[a, b]), i, a, j, b) for a in range(u) for b in range(u)]
    return edges


def gdm_match(edges, gst: float | None = None) -> list[tuple[int, int, int, int, float]]:
    """Greedy matching of sub-populations of candidate population pairs.

    The edges of `candidate_distances` are taken by ascending distance (ties by
    index) when neither sub-population is used yet this generation. With `gst`,
    only edges with distance < GST are taken (GDM); with None, every matched
    pair is (CONE-1). Returns (i, a, j, b, distance) tuples in matching order.
    """
    used: set[tuple[int, int]] = set()
    matched = []
    for d, i, a, j, b in sorted(edges):
        if gst is not None and not d < gst:
            break
        if (i, a) in used or (j, b) in used:
            continue
        used.update({(i, a), (j, b)})
        matched.append((i, a, j, b, d))
    return matched


def trend(values) -> np.ndarray | float:
    """Least-squares slope along axis 0 (per column for 2-D input)."""
    x = np.asarray(values, dtype=float)
    t = np.arange(len(x), dtype=float) - (len(x) - 1) / 2.0
    slope = np.tensordot(t, x - x.mean(axis=0), axes=(0, 0)) / max(float(t @ t), 1e-300)
    return float(slope) if np.ndim(slope) == 0 else slope


def fitness_stagnated(window) -> bool:
    """True when at least one population's fittest-controller fitness has not progressed:
    over the window rows [t-V, ..., t], none of rows 1.. exceeds row 0 for that column."""
    w = np.asarray(window, dtype=float)
    if w.ndim == 1:
        w = w[:, None]
    if len(w) < 2:
        return False
    return bool(np.any(w[1:].max(axis=0) <= w[0]))


def adapt_gst(gst: float, fitness_window, rec_window, delta: float = 0.05) -> float:
    """GDM rule (Sect. 2.3.1): on stagnation, recombinations between populations
    rose over the window -> GST - delta, else (flat or fell) -> GST + delta; clip to [0, 1]."""
    if not fitness_stagnated(fitness_window):
        return float(gst)
    step = -delta if trend(rec_window) > 1e-12 else delta
    return float(np.clip(gst + step, 0.0, 1.0))


def adapt_sst(sst: float, fitness_window, s_window, delta: float = 0.05) -> float:
    """SDM rule (Sect. 2.3.2): on stagnation, the S of at least one fittest controller
    rose -> SST - delta, fell -> SST + delta (both: the sign of the mean slope
    decides; none: unchanged); clip to [0, 1]."""
    if not fitness_stagnated(fitness_window):
        return float(sst)
    slopes = np.atleast_1d(trend(s_window))
    rose, fell = bool(np.any(slopes > 1e-12)), bool(np.any(slopes < -1e-12))
    if rose and fell:
        mean = float(slopes.mean())
        rose, fell = mean > 1e-12, mean < -1e-12
    step = -delta if rose else (delta if fell else 0.0)
    return float(np.clip(sst + step, 0.0, 1.0))
