"""Variation operators: shapes, bounds, mutation frequency, one-point structure, reproducibility."""

import numpy as np
import pytest

from cone_mj.evo.operators import (
    breed_between,
    breed_within,
    burst_mutate,
    cauchy_noise,
    clip_genes,
    crossover,
    n_elite,
)


def test_crossover_shapes_and_one_point_structure():
    """Each child gene comes from one parent: child 1 = a[:c] + b[c:], child 2 its complement, 1 <= c < L."""
    rng = np.random.default_rng(0)
    a, b = np.zeros((500, 24)), np.ones((500, 24))
    c1, c2 = crossover(rng, a, b)
    assert c1.shape == c2.shape == (500, 24)
    np.testing.assert_array_equal(c1 + c2, np.ones((500, 24)))  # complementary
    cuts = (c1 == 0).sum(axis=1)
    assert cuts.min() >= 1 and cuts.max() <= 23  # both parents always contribute
    for row, cut in zip(c1, cuts, strict=True):  # a prefix of a, then b
        np.testing.assert_array_equal(row, np.r_[np.zeros(cut), np.ones(24 - cut)])
    assert len(np.unique(cuts)) == 23  # every cut point occurs


def test_crossover_keeps_each_gene_from_a_parent():
    """With distinct parent values, every child gene equals the parent gene at its position."""
    rng = np.random.default_rng(1)
    a = rng.normal(size=144)
    b = rng.normal(size=144)
    c1, c2 = crossover(rng, a, b)
    assert c1.shape == (144,)
    assert np.all((c1 == a) | (c1 == b)) and np.all((c2 == a) | (c2 == b))
    assert np.all((c1 == a) != (c2 == a))


def test_same_seed_same_offspring():
    a, b = np.zeros((10, 144)), np.ones((10, 144))
    x = crossover(np.random.default_rng(7), a, b)
    y = crossover(np.random.default_rng(7), a, b)
    np.testing.assert_array_equal(x[0], y[0])
    m1 = burst_mutate(np.random.default_rng(3), a)
    m2 = burst_mutate(np.random.default_rng(3), a)
    np.testing.assert_array_equal(m1, m2)
    assert not np.array_equal(m1, burst_mutate(np.random.default_rng(4), a))


def test_mutation_frequency_close_to_p():
    """Over many draws the fraction of changed genes is p, overall and per gene position."""
    g = np.zeros((4000, 144))
    out = burst_mutate(np.random.default_rng(11), g, p=0.05)
    changed = out != g
    assert abs(changed.mean() - 0.05) < 0.002
    per_gene = changed.mean(axis=0)
    assert np.all(np.abs(per_gene - 0.05) < 0.025)
    more = burst_mutate(np.random.default_rng(11), g, p=0.2)
    assert (more != g).mean() == pytest.approx(0.2, abs=0.005)


def test_mutation_bounds_redraw_and_clip():
    """Noise stays in [-bound, bound] (redraw: never at the edge; clip: piles up at it); genes stay in
    range."""
    g = np.zeros((2000, 144))
    redraw = burst_mutate(np.random.default_rng(5), g, p=0.5, scale=0.3, bound=1.0, beyond="redraw")
    clip = burst_mutate(np.random.default_rng(5), g, p=0.5, scale=0.3, bound=1.0, beyond="clip")
    assert np.abs(redraw).max() <= 1.0 and np.sum(np.abs(redraw) == 1.0) == 0
    assert np.abs(clip).max() <= 1.0 and np.sum(np.abs(clip) == 1.0) > 1000  # ~19 % of Cauchy(0.3) draws
    edge = np.full((1000, 144), 9.9)
    out = burst_mutate(np.random.default_rng(6), edge, p=1.0)
    assert out.max() <= 10.0 and out.min() >= 8.9 and np.any(out == 10.0)
    assert np.all(edge == 9.9)  # the input is not changed


def test_cauchy_noise_is_heavy_tailed():
    """Redrawn Cauchy(0.3) noise: median |x| near the truncated Cauchy's (about 0.24), unlike a Gaussian."""
    x = cauchy_noise(np.random.default_rng(2), 200_000, 0.3, 1.0)
    assert np.abs(x).max() <= 1.0
    # truncated Cauchy: P(|x| < q | |x| < 1) = atan(q / 0.3) / atan(1 / 0.3) = 0.5 -> q = 0.3 tan(0.5
    # atan(10/3))
    q = 0.3 * np.tan(0.5 * np.arctan(1 / 0.3))
    assert np.median(np.abs(x)) == pytest.approx(q, rel=0.02)


def test_clip_genes():
    np.testing.assert_array_equal(clip_genes(np.array([-12.0, 0.5, 11.0])), [-10.0, 0.5, 10.0])
    np.testing.assert_array_equal(clip_genes(np.array([-2.0, 2.0]), -1, 1), [-1.0, 1.0])


def test_n_elite_floor():
    """Elite portion = floor(fraction x size): 25 % of 33 is 8 (paper's 200 -> 33 sub-populations)."""
    assert [n_elite(s, 0.25) for s in (300, 200, 50, 33, 16, 4, 3)] == [75, 50, 12, 8, 4, 1, 0]
    assert n_elite(300, 0.2) == 60 and n_elite(100, 0.29) == 29


def test_breed_within_uses_only_the_elite():
    """Children are made from elite genes only; each elite is a first parent in turn."""
    rng = np.random.default_rng(0)
    genomes = np.repeat(np.arange(20.0)[:, None], 24, axis=1)  # genotype k has every gene = k
    fitness = np.arange(20.0)  # the elite are genotypes 15..19
    children = breed_within(rng, genomes, fitness, 5, 20)
    assert children.shape == (20, 24)
    assert set(np.unique(children)) <= {15.0, 16.0, 17.0, 18.0, 19.0}
    firsts = children[0::2, 0]  # child 1 of pair k starts with its first parent
    np.testing.assert_array_equal(firsts, [19, 18, 17, 16, 15, 19, 18, 17, 16, 15])
    assert breed_within(rng, genomes, fitness, 5, 7).shape == (7, 24)


def test_breed_between_crosses_same_rank_elites():
    """Child k of side a mixes the (k mod E)-th ranked elites of a and b; child 2 goes to b."""
    rng = np.random.default_rng(0)
    ga = np.repeat(np.arange(10.0)[:, None], 24, axis=1)
    gb = 100 + ga
    fa, fb = np.arange(10.0), -np.arange(10.0)  # a's best is 9, b's best is 100
    ca, cb = breed_between(rng, ga, fa, gb, fb, 2, 10)
    assert ca.shape == cb.shape == (10, 24)
    for k in range(10):
        ra, rb = (9.0, 100.0) if k % 2 == 0 else (8.0, 101.0)
        assert set(np.unique(ca[k])) == {ra, rb} and set(np.unique(cb[k])) == {ra, rb}
        assert ca[k, 0] == ra and cb[k, 0] == rb
