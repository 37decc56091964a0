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


def _mix(x: np.ndarray) -> np.ndarray:
    """splitmix64 finaliser, elementwise on uint64."""
    with np.errstate(over="ignore"):
        x = x ^ (x >> np.uint64(30))
        x = x * _M1
        x = x ^ (x >> np.uint64(27))
        x = x * _M2
        return x ^ (x >> np.uint64(31))


def uniform(seeds: np.ndarray, *counters) -> np.ndarray:
    """U[0, 1) of shape broadcast(seeds, *counters), one draw per element."""
    with np.errstate(over="ignore"):
        x = np.asarray(seeds, dtype=np.uint64)
        for c in counters:
            x = _mix(x * _GOLD + np.asarray(c, dtype=np.uint64) + _GOLD)
        x = _mix(x)
    return (x >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)
