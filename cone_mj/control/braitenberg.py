"""A hand-written obstacle-avoiding prey (Braitenberg vehicle): the baseline prey policy."""

from __future__ import annotations

import numpy as np

from cone_mj.core.sensor_layout import IR_ANGLES_DEG
from cone_mj.world import noise

# Steering gain of a side sensor by its angle off the heading (deg), interpolated between these knots:
# the shipped sensors at 10, 45 and 90 deg get 1.6, 1.2 and 0.6. Sensors beyond 90 deg are the rear.
_GAIN_DEG, _GAIN = (10.0, 45.0, 90.0), (1.6, 1.2, 0.6)
BLOCK = 20  # iterations of noise drawn at once (a multiple of the 10-iteration turn period)


def sensor_weights(angles_deg=IR_ANGLES_DEG) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[int, int]]:
    """Left, right and rear weights over the IR sensors and the front pair (left, right), from their angles.

    Left-side readings (0 <= angle <= 90) speed up the left wheel (turn right, away), right-side ones
    (-90 <= angle <= 0) the right wheel; the front pair, the sensors nearest the heading on each side,
    detects a head-on obstacle. Shipped: left (0.6, 1.2, 1.6, 0, ...), rear on ir_6 and ir_7, pair (2, 3).
    """
    a = np.asarray(angles_deg, dtype=np.float64)
    left_side, right_side = (a >= 0) & (a <= 90), (a <= 0) & (a >= -90)
    if not left_side.any() or not right_side.any():
        raise ValueError(
            f"prey='braitenberg' is not allowed with IR sensors at {tuple(angles_deg)} deg: it steers "
            "with sensors on both sides of the heading (0-90 and -90-0 deg, core/sensor_layout.py)"
        )
    gain = np.interp(np.abs(a), _GAIN_DEG, _GAIN)
    front = (
        int(np.flatnonzero(left_side)[np.argmin(a[left_side])]),
        int(np.flatnonzero(right_side)[np.argmax(a[right_side])]),
    )
    return (
        np.where(left_side, gain, 0.0),
        np.where(right_side, gain, 0.0),
        np.where(np.abs(a) > 90, 1.0, 0.0),
        front,
    )


class BraitenbergPrey:
    """Cruise at top speed; steer away from whatever IR sees; flee forward from the rear.

    A head-on obstacle (both front sensors high) turns the prey on the spot in a
    direction drawn from its own noise stream, so it never stalls in a corner.
    """

    def __init__(self, jitter: float = 0.05):
        self.jitter = jitter
        self._left, self._right, self._rear, self._front = sensor_weights()
        self._seeds = None
        self._draws = None  # (first t, n_prey, jitter draws (B, BLOCK, m), turn signs (B, BLOCK // 10, m))

    def reset(self, seeds: np.ndarray) -> None:
        self._seeds = np.asarray(seeds, dtype=np.uint64)
        self._draws = None

    def _noise(self, t: int, m: int) -> tuple[np.ndarray, np.ndarray]:
        """The jitter draw (B, m) of iteration t and the turn sign (B, m) of its 10-iteration period.

        Both are pure functions of (seed, counters), drawn BLOCK iterations at a
        time: the same numbers, for a tenth of the calls. t may also be one iteration per simulation (B,)
        (the vector env's episodes are not in step); those are drawn directly.
        """
        if np.ndim(t):
            seeds, tb, idx = self._seeds[:, None], np.asarray(t)[:, None], np.arange(m)[None, :]
            draw = noise.uniform(seeds, tb // 10, idx, 2)
            return noise.uniform(seeds, tb, idx, 1), np.where(draw < 0.5, -1.0, 1.0)
        d = self._draws
        if d is None or d[1] != m or not d[0] <= t < d[0] + BLOCK:
            t0, idx = t - t % BLOCK, np.arange(m)[None, None, :]
            seeds = self._seeds[:, None, None]
            u = noise.uniform(seeds, np.arange(t0, t0 + BLOCK)[None, :, None], idx, 1)
            draw = noise.uniform(seeds, np.arange(t0 // 10, (t0 + BLOCK) // 10)[None, :, None], idx, 2)
            self._draws = d = (t0, m, u, np.where(draw < 0.5, -1.0, 1.0))
        return d[2][:, t - d[0]], d[3][:, t // 10 - d[0] // 10]

    def act(self, obs, t) -> np.ndarray:
        ir = obs.prey_ir  # (B, m, N_IR)
        left, right, rear = ir @ self._left, ir @ self._right, ir @ self._rear
        u, sign = self._noise(t, ir.shape[1])
        jam = np.minimum(ir[..., self._front[0]], ir[..., self._front[1]]) > 0.5
        base = 1.0 - 0.5 * np.maximum(left, right) + 0.5 * rear
        jitter = self.jitter * (u - 0.5)
        cmd = np.empty(ir.shape[:-1] + (2,))
        cmd[..., 0] = base + left - right + jitter
        cmd[..., 1] = base + right - left - jitter
        np.copyto(cmd[..., 0], sign, where=jam)
        np.copyto(cmd[..., 1], -sign, where=jam)
        return np.clip(cmd, -1.0, 1.0, out=cmd)
