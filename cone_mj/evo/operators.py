"""Pure variation operators of Nitschke, Schut & Eiben (2012), Sects. 2.4 and 3.3.

One-point crossover, burst mutation (per-gene Cauchy noise, Table 3: p = 0.05,
range [-1, 1]), clipping to the gene range, and the elite-based breeding of one
(sub-)population or of a matched pair of sub-populations. Every function takes
its randomness from the Generator it is given and never changes its inputs.
"""

from __future__ import annotations

import numpy as np

BEYOND = ("redraw", "clip")


def crossover(rng: np.random.Generator, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One-point crossover of parents `a`, `b` (shape (L,) or (k, L): k pairs at once).

    A cut c in [1, L-1] is drawn per pair; child 1 = a[:c] + b[c:], child 2 = b[:c] + a[c:].
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim not in (1, 2) or a.shape[-1] < 2:
        raise ValueError(
            f"parents must share a shape (L,) or (k, L) with L >= 2, got {a.shape} and {b.shape}"
        )
    length = a.shape[-1]
    cut = rng.integers(1, length, size=a.shape[:-1])
    first = np.arange(length) < np.expand_dims(cut, -1)
    return np.where(first, a, b), np.where(first, b, a)


def cauchy_noise(
    rng: np.random.Generator, n: int, scale: float, bound: float, beyond: str = "redraw"
) -> np.ndarray:
    """`n` Cauchy(0, scale) draws kept inside [-bound, bound]: draws beyond are redrawn or clipped."""
    if beyond not in BEYOND:
        raise ValueError(f"beyond={beyond!r} is not allowed; allowed: {', '.join(BEYOND)}")
    noise = scale * rng.standard_cauchy(n)
    if beyond == "clip":
        return np.clip(noise, -bound, bound)
    out_of_range = np.abs(noise) > bound
    while out_of_range.any():
        noise[out_of_range] = scale * rng.standard_cauchy(int(out_of_range.sum()))
        out_of_range = np.abs(noise) > bound
    return noise


def clip_genes(g: np.ndarray, low: float = -10.0, high: float = 10.0) -> np.ndarray:
    """Genes clipped to the gene range [low, high] (Table 3: [-10, 10])."""
    return np.clip(g, low, high)


def burst_mutate(
    rng: np.random.Generator,
    g: np.ndarray,
    p: float = 0.05,
    scale: float = 0.3,
    bound: float = 1.0,
    beyond: str = "redraw",
    low: float = -10.0,
    high: float = 10.0,
) -> np.ndarray:
    """Burst mutation: each gene, with probability p, gets bounded Cauchy noise; then clip to [low, high]."""
    g = np.array(g, dtype=float)
    mask = rng.random(g.shape) < p
    g[mask] += cauchy_noise(rng, int(mask.sum()), scale, bound, beyond)
    return clip_genes(g, low, high)


def n_elite(size: int, fraction: float) -> int:
    """Genotypes in the elite portion: floor(fraction x size) (tolerant to float error)."""
    return int(np.floor(fraction * size + 1e-9))


def rank(fitness: np.ndarray) -> np.ndarray:
    """Indices from fittest to least fit (stable: ties keep their order)."""
    return np.argsort(-np.asarray(fitness, dtype=float), kind="stable")


def breed_within(
    rng: np.random.Generator, genomes: np.ndarray, fitness: np.ndarray, n_elite: int, n_children: int
) -> np.ndarray:
    """Children of one (sub-)population (Sect. 3.3.4.3-4).

    Elite genotype k (cycled systematically by rank) pairs with a random elite
    genotype; each pair gives two children by one-point crossover, until
    `n_children` exist.
    """
    if n_children <= 0:
        return np.empty((0, genomes.shape[-1]))
    elite = genomes[rank(fitness)[:n_elite]]
    n_pairs = -(-n_children // 2)
    first = elite[np.arange(n_pairs) % n_elite]
    second = elite[rng.integers(n_elite, size=n_pairs)]
    c1, c2 = crossover(rng, first, second)
    return np.stack([c1, c2], axis=1).reshape(2 * n_pairs, -1)[:n_children]


def breed_between(
    rng: np.random.Generator,
    genomes_a: np.ndarray,
    fitness_a: np.ndarray,
    genomes_b: np.ndarray,
    fitness_b: np.ndarray,
    n_elite: int,
    n_children: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Children of a matched pair of sub-populations (Sect. 2.4 step 5, SPEC §5 GDM).

    The k-th ranked elites of both sides are crossed (ranks cycled); child 1
    goes to side a, child 2 to side b, until each side has `n_children`.
    """
    elite_a = genomes_a[rank(fitness_a)[:n_elite]]
    elite_b = genomes_b[rank(fitness_b)[:n_elite]]
    k = np.arange(n_children) % n_elite
    return crossover(rng, elite_a[k], elite_b[k])
