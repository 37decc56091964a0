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

    def reset(self, seeds: np.ndarray) -> None:
        self._seeds = np.asarray(seeds, dtype=np.uint64)

    def act(self, obs, t: int) -> np.ndarray:
        ir = obs.prey_ir  # (B, m, 8)
        left, right, rear = ir @ _LEFT, ir @ _RIGHT, ir @ _REAR
        idx = np.arange(ir.shape[1])
        u = noise.uniform(self._seeds[:, None], t, idx[None, :], 1)  # (B, m)
        sign = np.where(noise.uniform(self._seeds[:, None], t // 10, idx[None, :], 2) < 0.5, -1.0, 1.0)
        jam = np.minimum(ir[..., 2], ir[..., 3]) > 0.5
        base = 1.0 - 0.5 * np.maximum(left, right) + 0.5 * rear
        cmd_l = base + left - right + self.jitter * (u - 0.5)
        cmd_r = base + right - left - self.jitter * (u - 0.5)
        cmd_l = np.where(jam, sign, cmd_l)
        cmd_r = np.where(jam, -sign, cmd_r)
        return np.clip(np.stack([cmd_l, cmd_r], axis=-1), -1.0, 1.0)
