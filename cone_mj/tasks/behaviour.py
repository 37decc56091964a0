"""Behaviour labels of a predator's iteration and the switch counts behind S = A/N.

The classifier is pluggable: anything with `labels` (names) and
`classify(cmd, light) -> (B, n) int` can replace DefaultLabeller.
"""

from __future__ import annotations

import numpy as np

LABELS = ("idle", "search", "pursue", "orbit", "position")
_FRONT_LIGHT = np.array([1, 2, 3])  # light sensors at +45, 0, -45 deg


class DefaultLabeller:
    """SPEC §6 labels from the wheel commands and light sensors of one iteration.

    idle: both wheel commands below `idle` of top speed; search: moving, no prey
    sensed; orbit: prey sensed and turning hard (|left - right| > `turn`); pursue:
    prey sensed within +-45 deg of the heading; position: prey sensed, other motion.
    """

    labels = LABELS

    def __init__(self, idle: float = 0.1, turn: float = 1.0):
        self.idle, self.turn = idle, turn

    def classify(self, cmd: np.ndarray, light: np.ndarray) -> np.ndarray:
        sensed = light.max(axis=-1) > 0
        ahead = np.argmax(light, axis=-1)
        in_front = np.isin(ahead, _FRONT_LIGHT)
        hard_turn = np.abs(cmd[..., 0] - cmd[..., 1]) > self.turn
        idle = np.all(np.abs(cmd) < self.idle, axis=-1)
        out = np.full(cmd.shape[:-1], 4, dtype=np.int8)  # position
        out[sensed & in_front] = 2  # pursue
        out[sensed & hard_turn] = 3  # orbit
        out[~sensed] = 1  # search
        out[idle] = 0
        return out


class SwitchCounter:
    """Accumulates, per (simulation, predator), label changes A, possible changes N and label counts."""

    def __init__(self, shape: tuple[int, int], n_labels: int):
        self.switches = np.zeros(shape, dtype=np.int64)
        self.possible = np.zeros(shape, dtype=np.int64)
        self.counts = np.zeros(shape + (n_labels,), dtype=np.int64)
        self._prev = None
        self._rows = np.arange(shape[0])[:, None]
        self._cols = np.arange(shape[1])[None, :]

    def update(self, labels: np.ndarray, active: np.ndarray | None = None) -> None:
        """Add one iteration; `active` (B,) masks simulations whose epoch has ended."""
        live = np.ones(labels.shape[0], bool) if active is None else active
        inc = live[:, None].astype(np.int64)
        self.counts[self._rows, self._cols, labels] += inc  # each (sim, predator) once: no repeats
        if self._prev is not None:
            self.switches += (labels != self._prev) * inc
            self.possible += inc
        self._prev = labels
