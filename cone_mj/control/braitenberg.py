"""A hand-written obstacle-avoiding prey (Braitenberg vehicle): the baseline prey policy."""

from __future__ import annotations

import numpy as np

from cone_mj.world import noise

# IR order: +90, +45, +10, -10, -45, -90, -165, +165 (deg). Left-side readings speed
# up the left wheel (turn right, away), right-side ones the right wheel.
_LEFT = np.array([0.6, 1.2, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0])
_RIGHT = np.array([0.0, 0.0, 0.0, 1.6, 1.2, 0.6, 0.0, 0.0])
_REAR = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0])


class BraitenbergPrey:
    """Cruise at top speed; steer away from whatever IR sees; flee forward from the rear.

    A head-on obstacle (both front sensors high) turns the prey on the spot in a
    direction drawn from its own noise stream, so it never stalls in a corner.
    """

    def __init__(self, jitter: float = 0.05):
        self.jitter = jitter
        self._seeds = None
        self._sign = (None, None)  # (t // 10, sign): the turn direction changes every 10 iterations

    def reset(self, seeds: np.ndarray) -> None:
        self._seeds = np.asarray(seeds, dtype=np.uint64)
        self._sign = (None, None)

    def _turn_sign(self, t: int, idx: np.ndarray) -> np.ndarray:
        """-1 or 1 per (simulation, prey): a head-on obstacle's turn direction, drawn once per 10 iterations."""
        key, sign = self._sign
        if key != (t // 10, idx.shape) or sign is None:
            draw = noise.uniform(self._seeds[:, None], t // 10, idx[None, :], 2)
            sign = np.where(draw < 0.5, -1.0, 1.0)
            self._sign = ((t // 10, idx.shape), sign)
        return sign

    def act(self, obs, t: int) -> np.ndarray:
        ir = obs.prey_ir  # (B, m, 8)
        left, right, rear = ir @ _LEFT, ir @ _RIGHT, ir @ _REAR
        idx = np.arange(ir.shape[1])
        u = noise.uniform(self._seeds[:, None], t, idx[None, :], 1)  # (B, m)
        sign = self._turn_sign(t, idx)
        jam = np.minimum(ir[..., 2], ir[..., 3]) > 0.5
        base = 1.0 - 0.5 * np.maximum(left, right) + 0.5 * rear
        cmd_l = base + left - right + self.jitter * (u - 0.5)
        cmd_r = base + right - left - self.jitter * (u - 0.5)
        cmd_l = np.where(jam, sign, cmd_l)
        cmd_r = np.where(jam, -sign, cmd_r)
        return np.clip(np.stack([cmd_l, cmd_r], axis=-1), -1.0, 1.0)
