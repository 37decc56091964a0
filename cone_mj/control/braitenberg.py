"""A hand-written obstacle-avoiding prey (Braitenberg vehicle): the baseline prey policy."""

from __future__ import annotations

import numpy as np

from cone_mj.world import noise

# IR order: +90, +45, +10, -10, -45, -90, -165, +165 (deg). Left-side readings speed
# up the left wheel (turn right, away), right-side ones the right wheel.
_LEFT = np.array([0.6, 1.2, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0])
_RIGHT = np.array([0.0, 0.0, 0.0, 1.6, 1.2, 0.6, 0.0, 0.0])
_REAR = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0])
BLOCK = 20  # iterations of noise drawn at once (a multiple of the 10-iteration turn period)


class BraitenbergPrey:
    """Cruise at top speed; steer away from whatever IR sees; flee forward from the rear.

    A head-on obstacle (both front sensors high) turns the prey on the spot in a
    direction drawn from its own noise stream, so it never stalls in a corner.
    """

    def __init__(self, jitter: float = 0.05):
        self.jitter = jitter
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
        ir = obs.prey_ir  # (B, m, 8)
        left, right, rear = ir @ _LEFT, ir @ _RIGHT, ir @ _REAR
        u, sign = self._noise(t, ir.shape[1])
        jam = np.minimum(ir[..., 2], ir[..., 3]) > 0.5
        base = 1.0 - 0.5 * np.maximum(left, right) + 0.5 * rear
        jitter = self.jitter * (u - 0.5)
        cmd = np.empty(ir.shape[:-1] + (2,))
        cmd[..., 0] = base + left - right + jitter
        cmd[..., 1] = base + right - left - jitter
        np.copyto(cmd[..., 0], sign, where=jam)
        np.copyto(cmd[..., 1], -sign, where=jam)
        return np.clip(cmd, -1.0, 1.0, out=cmd)
