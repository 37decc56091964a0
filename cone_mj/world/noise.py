"""Counter-based random numbers: a pure function of (seed, counters).

Controllers that need randomness inside an epoch (heuristic predator,
Braitenberg prey) draw it from here, so a simulation's noise depends only on
its own epoch seed, never on how simulations are batched.
"""

from __future__ import annotations

import numpy as np

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLD = np.uint64(0x9E3779B97F4A7C15)


_S30, _S27, _S31 = np.uint64(30), np.uint64(27), np.uint64(31)


def _mix(x: np.ndarray) -> np.ndarray:
    """splitmix64 finaliser, elementwise on uint64; a new value, x is not changed.

    Callers hold np.errstate(over="ignore") (scalars warn on wrap-around).
    Arrays are updated in place after the first operation (fewer allocations).
    """
    x = x ^ (x >> _S30)
    if not isinstance(x, np.ndarray):  # a scalar seed
        x = x * _M1
        x = x ^ (x >> _S27)
        x = x * _M2
        return x ^ (x >> _S31)
    x *= _M1
    x ^= x >> _S27
    x *= _M2
    x ^= x >> _S31
    return x


def uniform(seeds: np.ndarray, *counters) -> np.ndarray:
    """U[0, 1) of shape broadcast(seeds, *counters), one draw per element."""
    with np.errstate(over="ignore"):
        x = np.asarray(seeds, dtype=np.uint64)
        for c in counters:
            x = _mix(x * _GOLD + np.asarray(c, dtype=np.uint64) + _GOLD)
        x = _mix(x)
    return (x >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)
