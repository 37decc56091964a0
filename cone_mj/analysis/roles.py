"""The paper's roles during captures (Sects. 4.1-4.3: pursuer, blocker, flanker, knocker, idle), named per
predator per iteration from the geometry relative to its nearest prey and the walls (rules:
docs/behaviour.md)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from cone_mj.world.config import SENSOR_RANGE, WorldConfig
from cone_mj.world.sensors import wrap_angle

ROLES = ("pursuer", "blocker", "flanker", "knocker", "idle", "other")
PURSUER, BLOCKER, FLANKER, KNOCKER, IDLE, OTHER = range(len(ROLES))


@dataclasses.dataclass(frozen=True)
class RoleLabeller:
    """Names each predator's role from poses and velocities (B, R, 3): x, y, heading / vx, vy, yaw rate."""

    half_side: float = 0.5  # m, the arena's half side (walls at +-half_side)
    top_speed: float = 0.5  # m/s, a predator's top speed
    sensor_range: float = SENSOR_RANGE  # m, beyond it a predator takes no part
    idle: float = 0.1  # fraction of top speed below which a predator is idle
    near: float = 0.12  # m centre to centre: close enough to collide with the prey at once
    knock_yaw: float = 4.0  # rad/s: turning this hard near the prey is circling it (a knocker)
    front: float = math.radians(60)  # bearing from the prey's way within which a predator is in front
    rear: float = math.radians(150)  # beyond this bearing a predator is behind
    closing: float = 0.3  # fraction of its speed a pursuer moves towards the prey
    prey_moving: float = 0.1  # fraction of top speed above which the prey's way is its velocity
    wall_near: float = 0.08  # m from a wall (centre to wall) within which a slow prey's way is away from it

    labels = ROLES

    @classmethod
    def for_world(cls, cfg: WorldConfig, **kwargs) -> RoleLabeller:
        """A labeller for a world's arena, speed and sensor range."""
        return cls(
            half_side=cfg.arena_side / 2,
            top_speed=cfg.predator_speed,
            sensor_range=cfg.sensor_range,
            **kwargs,
        )

    def prey_way(self, prey_pose: np.ndarray, prey_vel: np.ndarray) -> np.ndarray:
        """The direction (rad) each prey is going, (B, m): its velocity, else away from a near wall, else its
        heading."""
        speed = np.hypot(prey_vel[..., 0], prey_vel[..., 1])
        xy = prey_pose[..., :2]
        # inward normals of the walls within wall_near of the prey: a cornered prey's way out
        push = np.where(xy > self.half_side - self.wall_near, -1.0, 0.0) + np.where(
            xy < -self.half_side + self.wall_near, 1.0, 0.0
        )
        walled = np.any(push != 0, axis=-1)
        way = np.where(walled, np.arctan2(push[..., 1], push[..., 0]), prey_pose[..., 2])
        return np.where(
            speed > self.prey_moving * self.top_speed, np.arctan2(prey_vel[..., 1], prey_vel[..., 0]), way
        )

    def classify(self, pose: np.ndarray, velocity: np.ndarray, n_predators: int) -> np.ndarray:
        """Role index (B, n_predators) of every predator, relative to its nearest prey (see ROLES)."""
        pred, prey = pose[:, :n_predators], pose[:, n_predators:]
        pv, qv = velocity[:, :n_predators], velocity[:, n_predators:]
        offset = pred[:, :, None, :2] - prey[:, None, :, :2]  # (B, n, m, 2) prey -> predator
        dist = np.hypot(offset[..., 0], offset[..., 1])
        j = np.argmin(dist, axis=-1)  # nearest prey
        pick = lambda a: np.take_along_axis(a, j[..., None], axis=2)[:, :, 0]  # noqa: E731
        d, off = pick(dist), np.take_along_axis(offset, j[..., None, None], axis=2)[:, :, 0]
        way = np.take_along_axis(self.prey_way(prey, qv), j, axis=1)  # (B, n)
        bearing = np.abs(wrap_angle(np.arctan2(off[..., 1], off[..., 0]) - way))  # 0: in front, pi: behind
        speed = np.hypot(pv[..., 0], pv[..., 1])
        # speed to the prey
        toward = -(pv[..., 0] * off[..., 0] + pv[..., 1] * off[..., 1]) / np.maximum(d, 1e-9)

        near = d < self.near
        role = np.full(d.shape, OTHER)
        role[(bearing >= self.front) & ((toward > self.closing * speed) | near)] = (
            PURSUER  # chasing or pressing
        )
        role[(bearing >= self.front) & (bearing <= self.rear) & near] = FLANKER
        role[bearing < self.front] = BLOCKER
        role[near & (np.abs(pv[..., 2]) > self.knock_yaw)] = KNOCKER
        role[d > self.sensor_range] = OTHER
        role[(speed < self.idle * self.top_speed) & ~near] = IDLE  # still, and not holding the prey
        return role

    def classify_obs(self, obs) -> np.ndarray:
        """classify() of an Observation (its poses and velocities), for online use (the lesion)."""
        return self.classify(obs.pose, obs.velocity, obs.n_predators)


def trace_velocity(pose: np.ndarray, dt: float) -> np.ndarray:
    """Velocities (T, B, R, 3) from traced poses (T, B, R, 3): the motion during each iteration (the last
    repeated)."""
    step = np.diff(pose, axis=0)
    step[..., 2] = wrap_angle(step[..., 2])
    step = np.concatenate([step, step[-1:]], axis=0) if len(step) else np.zeros_like(pose)
    return step / dt


def label_trace(trace: dict, labeller: RoleLabeller, n_predators: int, dt: float) -> np.ndarray:
    """Role index (T, B, n_predators) of every traced iteration."""
    pose = trace["pose"]
    vel = trace_velocity(pose, dt)
    t, b = pose.shape[:2]
    flat = lambda a: a.reshape(t * b, *a.shape[2:])  # noqa: E731
    return labeller.classify(flat(pose), flat(vel), n_predators).reshape(t, b, n_predators)


def capture_mask(trace: dict, n_predators: int, near: float = 0.12, lead: int = 20) -> np.ndarray:
    """Iterations (T, B) in which a prey is captured or nearly so: captured, in the `lead` iterations before a
    capture, or with at least two predators within `near` of a prey."""
    captured = trace["captured"].any(axis=-1)  # (T, B)
    pose = trace["pose"]
    gap = pose[:, :, :n_predators, None, :2] - pose[:, :, None, n_predators:, :2]
    close = (np.hypot(gap[..., 0], gap[..., 1]) < near).sum(axis=2).max(axis=-1) >= 2
    soon = captured.copy()
    for k in range(1, lead + 1):  # a capture within the next k iterations
        soon[:-k] |= captured[k:]
    return soon | close


def composition(roles: np.ndarray, mask: np.ndarray, n_roles: int = len(ROLES)) -> np.ndarray:
    """Fraction (n_predators, n_roles) of the masked iterations each predator spent in each role (0 when
    none)."""
    picked = roles[mask]  # (N, n)
    counts = np.stack([(picked == r).sum(axis=0) for r in range(n_roles)], axis=-1).astype(float)
    return counts / max(len(picked), 1)


def team_roles(run_dir, lifetimes: int | None = None, iterations: int | None = None, controller=None) -> dict:
    """Replay a run's best team on its held-out lifetimes and label them: trace, roles, mask, evaluator,
    result."""
    from cone_mj.analysis.video import load_best_team, replay
    from cone_mj.core.seeds import TEST_LIFETIMES, heldout_seeds

    best = load_best_team(run_dir)
    seeds = [int(s) for s in heldout_seeds(best.setup.seed, lifetimes or TEST_LIFETIMES)]
    ev, res = replay(best, seeds, best.setup.factory.n_epochs, iterations, controller)
    labeller = RoleLabeller.for_world(ev.world.cfg)
    n = ev.n_predators
    roles = label_trace(res.trace, labeller, n, ev.world.cfg.iteration_time)
    return {
        "best": best,
        "evaluator": ev,
        "result": res,
        "roles": roles,
        "mask": capture_mask(res.trace, n, labeller.near),
    }


def role_composition(
    run_dir, lifetimes: int | None = None, iterations: int | None = None, during: str = "captures"
):
    """The role composition of a run's best team on its held-out lifetimes: a pandas frame with one row per
    predator x role (run, method, task, predator, role, fraction, iterations = the iterations counted), over
    the capture iterations (capture_mask) or, with during="all", over every iteration."""
    import pandas as pd

    from cone_mj.core import checks

    checks.choice("during", during, ("captures", "all"))
    out = team_roles(run_dir, lifetimes, iterations)
    mask = out["mask"] if during == "captures" else np.ones_like(out["mask"])
    frac = composition(out["roles"], mask)
    best = out["best"]
    return pd.DataFrame(
        [
            {
                "run": best.run_dir.name,
                "method": best.method,
                "task": best.setup.task.name,
                "predator": i,
                "role": role,
                "fraction": float(frac[i, r]),
                "iterations": int(mask.sum()),
            }
            for i in range(frac.shape[0])
            for r, role in enumerate(ROLES)
        ]
    )
