"""The batched seed hashing gives exactly numpy's SeedSequence streams of world.epoch_streams."""

import numpy as np

from cone_mj.world import seeding
from cone_mj.world.world import epoch_streams


def _cases():
    rng = np.random.default_rng(5)
    big = rng.integers(0, 2**63, 40, dtype=np.uint64) * np.uint64(2) + np.uint64(1)
    seeds = np.concatenate([np.arange(20, dtype=np.uint64), big,
                            np.array([2**64 - 1, 2**32, 2**32 - 1], dtype=np.uint64)])
    epochs = np.arange(len(seeds)) % 12
    epochs[-3:] = [2**32 - 1, 2**31, 0]
    return seeds, epochs


def test_noise_seeds_and_placements_match_numpy():
    seeds, epochs = _cases()
    assert seeding.supported(seeds, epochs)
    ref = [epoch_streams(s, e) for s, e in zip(seeds, epochs, strict=True)]
    assert np.array_equal(seeding.noise_seeds(seeds, epochs), np.array([n for _, n in ref], dtype=np.uint64))
    for (want, _), got in zip(ref, seeding.placements(seeds, epochs), strict=True):
        assert got.bit_generator.state == want.bit_generator.state
        assert np.array_equal(got.uniform(size=3), want.uniform(size=3))


def test_unsupported_epochs_are_reported():
    assert not seeding.supported(np.zeros(2, np.uint64), np.array([0, 2**32]))
    assert not seeding.supported(np.zeros(2, np.int64), np.array([0, 1]))
