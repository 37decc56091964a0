"""The held-out test's lifetimes: the evaluation seeds on which summary.json scores a run's best team, and on
which the read side replays it (baselines, roles, lesion, the capture video), apart from every evolution seed."""

from __future__ import annotations

import numpy as np

from cone_mj.core import seeds

TEST_LIFETIMES = 10  # held-out lifetimes on which summary.json reports the best team


def heldout_seeds(seed: int, n: int = TEST_LIFETIMES) -> np.ndarray:
    """Evaluation seeds of the held-out test, from the run seed, apart from every evolution seed."""
    return seeds.heldout_seeds(seed, n)
