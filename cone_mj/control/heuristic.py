"""Hand-coded pursuit predator (paper Sect. 3.5.1), for prey evolution and lesion experiments."""

from __future__ import annotations

import numpy as np

from cone_mj.core.sensor_layout import IR_ANGLES_DEG, SENSOR_RANGE
from cone_mj.world import noise
from cone_mj.world.sensors import prey_geometry, wrap_angle

_IR_ANGLES = np.radians(np.array(IR_ANGLES_DEG))
# the IR sensors within +-45 deg (shipped: 1-4)
_FRONT = np.flatnonzero(np.abs(np.array(IR_ANGLES_DEG)) <= 45.0)


class HeuristicPredator:
    """Head to a prey a light sensor sees, else to its last known position, else straight on.

    When IR sees an obstacle ahead (and no prey is in sight) the predator picks a
    random new heading pointing away from it. Randomness comes from the
    simulation's own noise seed.
    """

    def __init__(self, sensor_range: float = SENSOR_RANGE, wall_threshold: float = 0.3, arrive: float = 0.05):
        self.sensor_range, self.wall_threshold, self.arrive = sensor_range, wall_threshold, arrive
        self._seeds = None
        self.last = self.has_last = self.wander = None

    def reset(self, seeds: np.ndarray) -> None:
        self._seeds = np.asarray(seeds, dtype=np.uint64)
        self.last = self.has_last = self.wander = None

    def act(self, obs, t: int) -> np.ndarray:
        pose = obs.predator_pose  # (B, n, 3)
        b, n = pose.shape[:2]
        heading = pose[..., 2]
        if self.wander is None:
            self.wander = heading.copy()
            self.last = np.zeros((b, n, 2))
            self.has_last = np.zeros((b, n), dtype=bool)
        prey_xy = obs.prey_pose[..., :2]
        dist, _ = prey_geometry(pose, prey_xy)  # (B, n, m)
        nearest = np.argmin(dist, axis=-1)
        d_near = np.take_along_axis(dist, nearest[..., None], -1)[..., 0]
        seen = d_near < self.sensor_range
        near_xy = np.take_along_axis(prey_xy[:, None], nearest[..., None, None], axis=2)[:, :, 0]  # (B, n, 2)
        self.last = np.where(seen[..., None], near_xy, self.last)
        self.has_last |= seen

        to_last = self.last - pose[..., :2]
        reached = np.hypot(to_last[..., 0], to_last[..., 1]) < self.arrive
        self.has_last &= ~(reached & ~seen)

        ir = obs.predator_ir
        front = ir[..., _FRONT].max(axis=-1)
        blocked = (front > self.wall_threshold) & ~seen
        if blocked.any():
            obstacle = _IR_ANGLES[np.argmax(ir, axis=-1)]
            u = noise.uniform(self._seeds[:, None], t, np.arange(n)[None, :], 3)
            fresh = wrap_angle(heading + obstacle + np.pi + (u - 0.5) * (2 * np.pi / 3))
            self.wander = np.where(blocked, fresh, self.wander)
            self.has_last &= ~blocked

        desired = np.where(self.has_last, np.arctan2(to_last[..., 1], to_last[..., 0]), self.wander)
        err = wrap_angle(desired - heading)
        turn = np.clip(2.0 * err / np.pi, -1.0, 1.0)
        forward = np.clip(np.cos(err), 0.0, 1.0)
        cmd = np.stack([forward - turn, forward + turn], axis=-1)
        scale = np.maximum(1.0, np.abs(cmd).max(axis=-1, keepdims=True))
        return cmd / scale
