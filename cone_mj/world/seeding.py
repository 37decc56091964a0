"""numpy's SeedSequence hashing for a batch of epochs at once: the same seeds as epoch_streams, without a Python object per epoch.

An epoch's streams (world.epoch_streams) come from SeedSequence(seed,
spawn_key=(epoch,)) and (seed, (epoch, 1)); building those objects one by one
costs about 50 us an epoch, as much as a few batch iterations. Here the same
hash (O'Neill's seed_seq, as numpy implements it) runs on uint32 arrays over
all epochs, and the PCG64 seeding is done on Python ints. The results are
numpy's bit for bit (tests/world/test_seeding.py checks them against numpy);
seeds must be below 2**64 and epochs below 2**32, as the evaluator's are.
"""

from __future__ import annotations

import numpy as np

_POOL = 4
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED
_MIX_L, _MIX_R = np.uint32(0xCA01F9DD), np.uint32(0x4973F715)
_SHIFT = np.uint32(16)
_M32, _M128 = 0xFFFFFFFF, (1 << 128) - 1
_PCG_MULT = (0x2360ED051FC65DA4 << 64) | 0x4385DF649FCCF645


class _Hash:
    """The running hash constant of one mix_entropy or generate_state call (the same for every epoch)."""

    def __init__(self, init: int, mult: int):
        self.const, self.mult = init, mult

    def __call__(self, value: np.ndarray) -> np.ndarray:
        value = value ^ np.uint32(self.const)
        self.const = (self.const * self.mult) & _M32
        value *= np.uint32(self.const)
        value ^= value >> _SHIFT
        return value


def _mix(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    r = _MIX_L * x - _MIX_R * y
    r ^= r >> _SHIFT
    return r


def _entropy(seeds: np.ndarray, spawn: list[np.ndarray]) -> list[np.ndarray]:
    """The assembled entropy words: the seed's two 32-bit words padded to the pool size, then the spawn key."""
    s = np.asarray(seeds, dtype=np.uint64)
    zero = np.zeros(len(s), np.uint32)
    lo, hi = (s & np.uint64(_M32)).astype(np.uint32), (s >> np.uint64(32)).astype(np.uint32)
    return [lo, hi, zero, zero] + [np.asarray(k, np.uint32) + zero for k in spawn]


def _pool(words: list[np.ndarray]) -> list[np.ndarray]:
    """SeedSequence.mix_entropy on each epoch's words: the 4-word pool, (B,) uint32 each."""
    h = _Hash(_INIT_A, _MULT_A)
    mixer = [h(w) for w in words[:_POOL]]
    for src in range(_POOL):
        for dst in range(_POOL):
            if src != dst:
                mixer[dst] = _mix(mixer[dst], h(mixer[src]))
    for w in words[_POOL:]:
        for dst in range(_POOL):
            mixer[dst] = _mix(mixer[dst], h(w))
    return mixer


def _state64(pool: list[np.ndarray], n: int) -> np.ndarray:
    """SeedSequence.generate_state(n, np.uint64) per epoch, (B, n) uint64."""
    h = _Hash(_INIT_B, _MULT_B)
    words = [h(pool[i % _POOL]) for i in range(2 * n)]
    lo, hi = np.stack(words[0::2], axis=1).astype(np.uint64), np.stack(words[1::2], axis=1).astype(np.uint64)
    return lo | (hi << np.uint64(32))


def noise_seeds(seeds: np.ndarray, epochs: np.ndarray) -> np.ndarray:
    """Controller noise seed of each epoch, (B,) uint64: epoch_streams(seeds[b], epochs[b])[1]."""
    return _state64(_pool(_entropy(seeds, [epochs, 1])), 1)[:, 0]


def supported(seeds: np.ndarray, epochs: np.ndarray) -> bool:
    """Whether these seeds and epochs hash as one word layout here (uint64 seeds, epochs in [0, 2**32))."""
    e = np.asarray(epochs)
    return np.asarray(seeds).dtype == np.uint64 and (not e.size or (e.min() >= 0 and e.max() <= _M32))


def placements(seeds: np.ndarray, epochs: np.ndarray):
    """Each epoch's start-position generator in turn, as epoch_streams gives it.

    One Generator is reused: the one yielded is valid until the next is asked for.
    """
    rng = np.random.Generator(np.random.PCG64(0))
    for state in placement_states(seeds, epochs):
        rng.bit_generator.state = state
        yield rng


def placement_states(seeds: np.ndarray, epochs: np.ndarray) -> list[dict]:
    """PCG64 state of each epoch's start-position generator: epoch_streams(seeds[b], epochs[b])[0].bit_generator.state."""
    val = _state64(_pool(_entropy(seeds, [epochs])), 4)
    out = []
    for v0, v1, v2, v3 in val.tolist():
        init_state, init_seq = (v0 << 64) | v1, (v2 << 64) | v3
        inc = ((init_seq << 1) | 1) & _M128
        state = ((inc + init_state) * _PCG_MULT + inc) & _M128  # pcg_setseq_128_srandom_r
        out.append({"bit_generator": "PCG64", "state": {"state": state, "inc": inc}, "has_uint32": 0, "uinteger": 0})
    return out
