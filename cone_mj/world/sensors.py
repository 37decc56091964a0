"""IR proximity (from MuJoCo rangefinders) and emulated light sensors, vectorised."""

from __future__ import annotations

import numpy as np

from cone_mj.core.sensor_layout import LIGHT_ANGLES_DEG
from cone_mj.world.config import ROBOT_RADIUS

LIGHT_ANGLES = np.radians(np.array(LIGHT_ANGLES_DEG))
assert np.all(np.abs(LIGHT_ANGLES) <= np.pi), "light_readings' wrap needs sensor angles within +-pi"
_TWO_PI = 2 * np.pi


def ir_readings(distances: np.ndarray, sensor_range: float) -> np.ndarray:
    """Rangefinder distances (-1 = nothing hit) -> 1 - d/range within range, else 0."""
    d = np.asarray(distances)
    seen = (d >= 0.0) & (d < sensor_range)
    return np.where(seen, 1.0 - np.clip(d, 0.0, None) / sensor_range, 0.0)


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles into [-pi, pi): (a + pi) mod 2 pi - pi, bit for bit.

    Float `%` is slow in numpy (about 17 ns an element); when every a + pi lies
    in [-2 pi, 4 pi), as differences of two wrapped angles do, one conditional
    add or subtract of 2 pi gives exactly numpy's result (fmod is exact there,
    and y - 2 pi for y in [2 pi, 4 pi) is exact by Sterbenz's lemma); other
    inputs take `%`.
    """
    y = np.asarray(a) + np.pi
    if not isinstance(y, np.ndarray) or y.size == 0 or not (y.min() >= -_TWO_PI and y.max() < 2 * _TWO_PI):
        return y % _TWO_PI - np.pi
    return _wrap_shifted(y)


def _wrap_shifted(y: np.ndarray) -> np.ndarray:
    """wrap_angle(a) from y = a + pi, a fresh array with every value in [-2 pi, 4 pi), in place."""
    np.add(y, _TWO_PI, out=y, where=y < 0.0)
    np.subtract(y, _TWO_PI, out=y, where=y >= _TWO_PI)
    y -= np.pi
    return y


def prey_geometry(pred_pose: np.ndarray, prey_xy: np.ndarray):
    """Surface distance (B, n, m) and bearing relative to heading (B, n, m) of each prey."""
    delta = prey_xy[:, None, :, :] - pred_pose[:, :, None, :2]
    dist = np.hypot(delta[..., 0], delta[..., 1]) - 2 * ROBOT_RADIUS
    bearing = wrap_angle(np.arctan2(delta[..., 1], delta[..., 0]) - pred_pose[:, :, None, 2])
    return dist, bearing


def closeness(dist: np.ndarray, sensor_range: float) -> np.ndarray:
    """Surface distances -> 1 - d/r within range, else 0 (what a light sensor facing the prey reads)."""
    return np.where(dist < sensor_range, 1.0 - np.clip(dist, 0.0, None) / sensor_range, 0.0)


def prey_proximity(pred_xy: np.ndarray, prey_xy: np.ndarray, sensor_range: float) -> np.ndarray:
    """Each predator's closeness to its nearest prey, (B, n_pred): 1 - d/r within range, else 0.

    d is the surface distance, so this is the strongest light reading a full
    ring of sensors would give; the approach term of the fitness uses it.
    """
    delta = prey_xy[:, None, :, :] - pred_xy[:, :, None, :]
    dist = np.hypot(delta[..., 0], delta[..., 1]) - 2 * ROBOT_RADIUS
    return closeness(dist, sensor_range).max(axis=2)


def light_readings(
    pred_pose: np.ndarray, prey_xy: np.ndarray, sensor_range: float, aperture: float
) -> np.ndarray:
    """Light sensors (B, n_pred, N_LIGHT): 1 - d/r for a prey within range inside the sensor's aperture.

    pred_pose: (B, n_pred, 3) x, y, heading; prey_xy: (B, n_prey, 2). The maximum
    over prey is taken; occlusion by other robots is ignored. The reading of
    each prey is computed once per (predator, prey), then masked per sensor.
    """
    dist, bearing = prey_geometry(pred_pose, prey_xy)
    # bearing is wrapped and |LIGHT_ANGLES| <= pi, so bearing - angle + pi is in [-pi, 3 pi]: no range check.
    shifted = bearing[..., None] - LIGHT_ANGLES  # (B, n, m, N_LIGHT)
    shifted += np.pi
    off = _wrap_shifted(shifted)
    inside = np.abs(off) <= aperture / 2
    value = np.where(inside, closeness(dist, sensor_range)[..., None], 0.0)
    return value.max(axis=2)
