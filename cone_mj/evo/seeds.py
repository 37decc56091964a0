"""Every random stream of a run, derived from the run seed with SeedSequence, and exact Generator state as JSON.

The method's Generator and a uint64 seed per evaluation come from separate
spawn keys, so results do not depend on batching or on how many workers evaluate.
"""

from __future__ import annotations

import json

import numpy as np

_METHOD_KEY, _EVAL_KEY, _VALIDATION_KEY = 0, 1, 2  # spawn keys: method Generator, evaluations, validation


def method_rng(seed: int) -> np.random.Generator:
    """The Generator a method draws everything from, derived from the run seed."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(_METHOD_KEY,))))


def evaluation_seeds(seed: int, generation: int, phase: int, n: int) -> np.ndarray:
    """uint64 seeds of the `n` evaluations of one phase of one generation (SeedSequence-derived)."""
    ss = np.random.SeedSequence(seed, spawn_key=(_EVAL_KEY, int(generation), int(phase)))
    return ss.generate_state(n, dtype=np.uint64) if n else np.zeros(0, dtype=np.uint64)


def validation_seeds(seed: int, n: int) -> np.ndarray:
    """uint64 seeds of the `n` validation lifetimes on which every generation's candidate team is scored:
    the same in every generation, apart from every evolution seed (and from the runner's held-out test)."""
    ss = np.random.SeedSequence(seed, spawn_key=(_VALIDATION_KEY,))
    return ss.generate_state(n, dtype=np.uint64) if n else np.zeros(0, dtype=np.uint64)


def rng_to_json(rng: np.random.Generator) -> str:
    """A Generator's exact state as JSON text (no pickle)."""
    return json.dumps(rng.bit_generator.state)


def rng_from_json(text: str) -> np.random.Generator:
    """The Generator whose state `rng_to_json` wrote."""
    state = json.loads(text)
    bit_generator = getattr(np.random, state["bit_generator"])()
    bit_generator.state = state
    return np.random.Generator(bit_generator)
