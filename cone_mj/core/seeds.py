"""Seeds given by users: non-negative integers below 2**64 (the evaluator's uint64 seeds)."""

from __future__ import annotations

import numbers


def check_seed(seed, name: str = "seed") -> int:
    """The seed as an int; ValueError naming the value otherwise (a bool, a float, negative, 2**64 or more)."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or not 0 <= seed < 2**64:
        raise ValueError(f"{name}={seed!r} is not allowed: it must be a non-negative integer below 2**64")
    return int(seed)
