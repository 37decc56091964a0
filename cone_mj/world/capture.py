"""Capture rules, decided each iteration from MuJoCo contacts (not distances)."""

from __future__ import annotations

import numpy as np

RULES = ("collision", "contact_k", "immobilized")


def check_rule(rule: str, k: int) -> None:
    if rule not in RULES:
        raise ValueError(f"capture rule {rule!r} is not allowed: choose one of {', '.join(RULES)}")
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise ValueError(f"capture k={k!r} is not allowed: it must be an integer >= 1")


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
