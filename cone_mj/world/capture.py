"""Capture rules, decided each iteration from MuJoCo contacts (not distances)."""

from __future__ import annotations

import numpy as np

from cone_mj.core import checks

RULES = ("collision", "contact_k", "immobilized")


def check_rule(rule: str, k: int) -> None:
    """A capture rule and its k, or one line naming the bad value."""
    checks.choice("rule", rule, RULES)
    checks.integer("k", k, 1)


def captured(rule: str, k: int, touching: np.ndarray, prey_moved: np.ndarray, eps: float) -> np.ndarray:
    """Which prey are captured this iteration, (B, n_prey) bool.

    touching: (B, n_pred, n_prey) predator shell in contact with prey shell;
    prey_moved: (B, n_prey) distance each prey travelled during the iteration.
    - collision: at least one predator touches the prey;
    - contact_k: at least k predators touch it;
    - immobilized: at least k touch it and it moved less than eps.
    """
    n_touch = touching.sum(axis=1)
    if rule == "collision":
        return n_touch >= 1
    if rule == "contact_k":
        return n_touch >= k
    if rule == "immobilized":
        return (n_touch >= k) & (prey_moved < eps)
    raise ValueError(f"capture rule {rule!r} is not allowed: choose one of {', '.join(RULES)}")
