"""The world: one compiled model and the operations every face shares.

Every method takes a sim (BatchSim or DataSim) and works on (B, ...) arrays:
start placement, observation (IR, light, poses), wheel commands, contacts.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cone_mj.world import sensors
from cone_mj.world.builder import build
from cone_mj.world.config import ROBOT_RADIUS, WorldConfig
from cone_mj.world.pose import POSES


@dataclasses.dataclass
class Observation:
    """What the robots sense at one iteration, for a batch of simulations."""

    ir: np.ndarray  # (B, R, N_IR) IR readings of every robot, predators first
    light: np.ndarray  # (B, n_pred, N_LIGHT) light readings of the predators
    pose: np.ndarray  # (B, R, 3) x, y, heading
    velocity: np.ndarray  # (B, R, 3) vx, vy, yaw rate
    n_predators: int

    @property
    def predator_ir(self) -> np.ndarray:
        return self.ir[:, : self.n_predators]

    @property
    def prey_ir(self) -> np.ndarray:
        return self.ir[:, self.n_predators :]

    @property
    def predator_pose(self) -> np.ndarray:
        return self.pose[:, : self.n_predators]

    @property
    def prey_pose(self) -> np.ndarray:
        return self.pose[:, self.n_predators :]


class World:
    """A compiled arena with a team, and the shared world operations."""

    def __init__(self, cfg: WorldConfig):
        self.cfg = cfg
        self.model, self.layout = build(cfg)
        lay = self.layout
        self._pose = POSES[cfg.physics](lay.qpos_adr, lay.dof_adr)
        top = np.array([cfg.wheel_speed(prey=n.startswith("prey")) for n in lay.names])
        self._top = top[:, None]  # (R, 1) rad/s
        # Wheel actuators usually come in order: then a slice replaces the fancy
        # indexing of every iteration. (The IR readings keep theirs: its result's
        # memory layout decides how BLAS sums the prey's matrix products.)
        self._ctrl = _as_slice(lay.ctrl_idx)

    # -- placement ---------------------------------------------------------
    def sample_starts(self, rng: np.random.Generator) -> np.ndarray:
        """Non-overlapping positions and uniform headings (R, 3) for one epoch."""
        cfg, n = self.cfg, self.cfg.n_robots
        half = cfg.arena_side / 2 - cfg.wall_margin - ROBOT_RADIUS
        min_gap = 2 * ROBOT_RADIUS + cfg.start_spacing
        xy = np.empty((n, 2))
        for i in range(n):
            for _ in range(10_000):
                p = rng.uniform(-half, half, size=2)
                if i == 0:
                    break
                d = xy[:i] - p
                if np.hypot(d[:, 0], d[:, 1]).min() >= min_gap:
                    break
            else:
                raise ValueError(f"arena_side={cfg.arena_side} is too small to place {n} robots apart")
            xy[i] = p
        heading = rng.uniform(-np.pi, np.pi, size=n)
        return np.column_stack([xy, heading])

    def place(self, sim, starts: np.ndarray, ids: np.ndarray | None = None) -> None:
        """Reset every simulation and put robots at starts (B, R, 3), at rest.

        ids: reset and place only these simulations, starts (len(ids), R, 3); the others are untouched."""
        sim.reset(ids)
        if ids is None:
            self._pose.write(sim.qpos, starts)
            sim.qvel[:] = 0.0
            sim.ctrl[:] = 0.0
        else:
            qpos = sim.qpos[ids]  # the model defaults the reset wrote (e.g. the wheel model's height)
            self._pose.write(qpos, starts)
            sim.qpos[ids] = qpos
            sim.qvel[ids] = 0.0
            sim.ctrl[ids] = 0.0
        sim.sense(ids)

    # -- observation -------------------------------------------------------
    def poses(self, sim) -> np.ndarray:
        """x, y, heading of every robot, (B, R, 3)."""
        return self._pose.read(sim.qpos)

    def xy(self, sim) -> np.ndarray:
        """x, y of every robot, (B, R, 2): poses(sim)[..., :2] without computing headings."""
        return self._pose.xy(sim.qpos)

    def observe(self, sim) -> Observation:
        pose = self.poses(sim)
        vel = self._pose.velocity(sim.qvel)
        ir = sensors.ir_readings(sim.sensordata[:, self.layout.ir_adr], self.cfg.sensor_range)
        npred = self.cfg.n_predators
        light = sensors.light_readings(
            pose[:, :npred], pose[:, npred:, :2], self.cfg.sensor_range, self.cfg.light_aperture
        )
        return Observation(ir=ir, light=light, pose=pose, velocity=vel, n_predators=npred)

    def touching(self, sim) -> np.ndarray:
        """Predator-prey shell contacts at the sensed state, (B, n_pred, n_prey) bool."""
        return sim.sensordata[:, self.layout.contact_adr] < 0

    # -- actuation ---------------------------------------------------------
    def command(self, sim, commands: np.ndarray) -> None:
        """Wheel commands (B, R, 2) as fractions of each robot's top speed, clipped to [-1, 1]."""
        value = np.clip(commands, -1.0, 1.0)
        value *= self._top
        if self._ctrl is None:
            sim.ctrl[:, self.layout.ctrl_idx] = value
        else:
            sim.ctrl[:, self._ctrl] = value.reshape(len(value), -1)

    def upright(self, sim) -> np.ndarray:
        """Cosine of each robot's tilt, (B, R): 1 is flat."""
        return self._pose.upright(sim.qpos)


def _as_slice(index: np.ndarray) -> slice | None:
    """The slice equal to index.ravel() when that is a run of consecutive integers, else None."""
    flat = np.asarray(index).ravel()
    if len(flat) and np.array_equal(flat, np.arange(flat[0], flat[0] + len(flat))):
        return slice(int(flat[0]), int(flat[0]) + len(flat))
    return None
