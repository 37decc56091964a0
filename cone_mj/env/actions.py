"""Wheel commands as every face takes them: real numbers of the spec's shape, finite, or one line saying why
not.

Real means what numpy casts to float64 safely (bool, integers, floats up to 64 bits), the rule of
gymnasium's Box.contains: a complex action would silently lose its imaginary part, an object or text
array would be cast element by element unchecked.
"""

from __future__ import annotations

import numpy as np

WHAT = "one (left, right) wheel command in [-1, 1] per predator"

_DTYPE_WHY = {
    "c": "a complex value would lose its imaginary part",
    "O": "an object array is not cast element by element",
    "U": "text is not parsed",
    "S": "text is not parsed",
}


def _shown(value) -> str:
    """A short one-line rendering of a value that is not an array."""
    text = " ".join(repr(value).split())
    return text if len(text) <= 60 else text[:57] + "..."


def as_wheels(
    value, shape: tuple[int, ...], *, call: str = "env.step(action)", name: str = "action", what: str = WHAT
) -> np.ndarray:
    """`value` as a float64 array of exactly `shape`, finite; ValueError "call: name ... is not allowed: ..."
    otherwise.

    Values outside [-1, 1] are kept (World.command clips them, as MuJoCo clamps a limited actuator).
    """
    want, be = f"real numbers of shape {shape}", "are" if name.endswith("s") else "is"
    if isinstance(value, np.ndarray):
        arr = value
    else:
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError):
            raise ValueError(f"{call}: {name} {_shown(value)} {be} not allowed: expected {want}") from None
    if not np.can_cast(arr.dtype, np.float64):
        why = _DTYPE_WHY.get(arr.dtype.kind, "it does not cast to float64 safely")
        shown = (
            f"of dtype {arr.dtype}"
            if isinstance(value, np.ndarray) or arr.dtype.kind in "cO"
            else _shown(value)
        )
        raise ValueError(
            f"{call}: {name} {shown} {be} not allowed: expected {want} (bool, integer or float up to "
            f"64 bits; {why})"
        )
    if arr.shape != shape:
        raise ValueError(f"{call}: {name} of shape {arr.shape} {be} not allowed: expected {shape}, {what}")
    cmd = np.asarray(arr, dtype=np.float64)
    bad = ~np.isfinite(cmd)
    if bad.any():
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{call}: {name} hold{'' if be == 'are' else 's'} {int(bad.sum())} non-finite values (NaN or "
            "inf), the first at "
            f"index {first}: every wheel command must be finite"
        )
    return cmd


def check_action(action, n_predators: int) -> np.ndarray:
    """Check a dm_control action: wheel commands (n_predators, 2) as float64.

    Values outside [-1, 1] are clipped (as MuJoCo clamps a limited actuator), not refused.

    Args:
        action (ArrayLike): one (left, right) wheel command per predator.
        n_predators: the team's size.

    Returns:
        The commands as a float64 (n_predators, 2) array.

    Raises:
        ValueError: another dtype or shape, or a value that is not finite (one line).
    """
    return as_wheels(action, (n_predators, 2))
