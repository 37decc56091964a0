"""Where each physics keeps a robot's pose in qpos/qvel: a free joint (wheels) or x, y, yaw joints
(planar)."""

from __future__ import annotations

import mujoco
import numpy as np

from cone_mj.world.sensors import wrap_angle


class FreePose:
    """Wheel model: a free joint `root` (x, y, z, quaternion; world linear and local angular velocity)."""

    root = "root"

    def __init__(self, qpos_adr: np.ndarray, dof_adr: np.ndarray):
        self._xy = qpos_adr[:, None] + np.arange(2)  # (R, 2)
        self._quat = qpos_adr[:, None] + np.arange(3, 7)  # (R, 4)
        self._lin = dof_adr[:, None] + np.arange(2)
        self._yawrate = dof_adr + 5

    def read(self, qpos: np.ndarray) -> np.ndarray:
        """x, y, heading (B, R, 3)."""
        q = qpos[:, self._quat]
        w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
        yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return np.concatenate([qpos[:, self._xy], yaw[..., None]], axis=-1)

    def xy(self, qpos: np.ndarray) -> np.ndarray:
        """x, y (B, R, 2), without the heading."""
        return qpos[:, self._xy]

    def velocity(self, qvel: np.ndarray) -> np.ndarray:
        """vx, vy, yaw rate (B, R, 3)."""
        return np.concatenate([qvel[:, self._lin], qvel[:, self._yawrate][..., None]], axis=-1)

    def write(self, qpos: np.ndarray, starts: np.ndarray) -> None:
        """Put robots flat at starts (B, R, 3) (z stays at the model default)."""
        qpos[:, self._xy] = starts[..., :2]
        half = starts[..., 2] / 2
        quat = np.zeros(starts.shape[:-1] + (4,))
        quat[..., 0], quat[..., 3] = np.cos(half), np.sin(half)
        qpos[:, self._quat] = quat

    def upright(self, qpos: np.ndarray) -> np.ndarray:
        """Cosine of each robot's tilt (B, R)."""
        q = qpos[:, self._quat]
        return 1 - 2 * (q[..., 1] ** 2 + q[..., 2] ** 2)


class PlanarPose:
    """Planar model: slide joints root_x, root_y and hinge root_yaw, consecutive in qpos and qvel."""

    root = "root_x"

    def __init__(self, qpos_adr: np.ndarray, dof_adr: np.ndarray):
        self._q = qpos_adr[:, None] + np.arange(3)
        self._v = dof_adr[:, None] + np.arange(3)

    def read(self, qpos: np.ndarray) -> np.ndarray:
        pose = qpos[:, self._q]
        pose[..., 2] = wrap_angle(pose[..., 2])  # the hinge angle accumulates turns
        return pose

    def xy(self, qpos: np.ndarray) -> np.ndarray:
        return qpos[:, self._q[:, :2]]

    def velocity(self, qvel: np.ndarray) -> np.ndarray:
        return qvel[:, self._v]

    def write(self, qpos: np.ndarray, starts: np.ndarray) -> None:
        qpos[:, self._q] = starts

    def upright(self, qpos: np.ndarray) -> np.ndarray:
        return np.ones(qpos.shape[:1] + self._q.shape[:1])


POSES = {"wheels": FreePose, "planar": PlanarPose}


def root_joint(model: mujoco.MjModel, physics: str, robot: str) -> int:
    """Joint id of the first pose joint of a robot."""
    return model.joint(f"{robot}/{POSES[physics].root}").id
