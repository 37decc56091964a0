"""Physical settings of the world, validated once, shared by every face."""

from __future__ import annotations

import dataclasses
import math

from cone_mj.core import checks
from cone_mj.core.layout import N_LIGHT
from cone_mj.core.sensor_layout import SENSOR_RANGE  # the sensors' own module; the default of sensor_range

ROBOT_RADIUS = 0.0275  # m, Khepera I body
WHEEL_RADIUS = 0.008  # m
MAX_ARENA_SIDE = 100.0  # m: ten times the paper's arena; far beyond it MuJoCo's float precision degrades
START_DENSITY = 0.45  # largest area fraction the robots' start exclusion disks may fill
PHYSICS = ("wheels", "planar")  # wheels on a floor (khepera.xml) or the planar model (khepera_planar.xml)
# Planar model parameters chosen to match the wheel model (docs/world.md, benchmarks/capture_agreement.py).
# The wheel model's own values are its MJCF's; the planar ones match its capture statistics (within 15 %).
PLANAR_PUSH_FORCE = 0.7  # N, the planar wheels' grip: wheel friction 0.9 x weight 0.08 kg x g
WALL_FRICTION = {"wheels": 1.0, "planar": 0.2}  # robot-wall sliding friction per physics
ROBOT_FRICTION = {"wheels": 0.1, "planar": 0.8}  # robot-robot sliding friction per physics


@dataclasses.dataclass(frozen=True)
class WorldConfig:
    """Everything that fixes the compiled MuJoCo model and the iteration."""

    n_predators: int = 3
    n_prey: int = 1
    arena_side: float = 10.0  # m (the paper's 1,000 cm)
    predator_speed: float = 0.5  # m/s, top speed of a predator
    prey_speed_ratio: float = 1.2  # prey is 20 % faster (paper Sect. 3.2.2)
    iteration_time: float = 0.1  # s simulated per control iteration
    n_substeps: int = 5  # MuJoCo steps per iteration
    wheel_kv: float = 1.6e-4  # velocity-actuator gain (N m s / rad)
    wheel_torque: float = 0.003  # N m, actuator force limit
    sensor_range: float = SENSOR_RANGE
    light_aperture: float = 2 * math.pi / N_LIGHT
    wall_margin: float = 0.1  # m kept free between start positions and walls
    start_spacing: float = 0.1  # m minimum gap between robots at the start
    physics: str = "wheels"  # "wheels" (wheel-floor contacts) or "planar" (the fast planar model)
    push_force: float = PLANAR_PUSH_FORCE  # planar only: N, the wheels' sideways grip
    wall_friction: float | None = None  # robot-wall sliding friction; None: the physics' default
    robot_friction: float | None = None  # robot-robot sliding friction; None: the physics' default

    def __post_init__(self):
        checks.choice("physics", self.physics, PHYSICS)
        checks.integer("n_predators", self.n_predators, 1, 16)
        checks.integer("n_prey", self.n_prey, 1, 4)
        checks.integer("n_substeps", self.n_substeps, 1, 1000)
        for name in (
            "arena_side",
            "predator_speed",
            "prey_speed_ratio",
            "iteration_time",
            "wheel_kv",
            "wheel_torque",
            "sensor_range",
            "light_aperture",
            "push_force",
        ):
            checks.positive(name, getattr(self, name))
        min_side = self.min_arena_side
        if self.arena_side < min_side:
            raise checks.CheckError(
                "arena_side",
                self.arena_side,
                f"it must be at least {min_side:.2f} m",
                f"arena_side={self.arena_side!r} is not allowed for {self.n_robots} robots: "
                f"it must be at least {min_side:.2f} m",
            )
        if self.arena_side > MAX_ARENA_SIDE:
            raise checks.CheckError("arena_side", self.arena_side, f"it must be at most {MAX_ARENA_SIDE:g} m")
        if self.light_aperture > 2 * math.pi:
            raise checks.CheckError("light_aperture", self.light_aperture, "at most 2*pi")
        for name in ("wall_friction", "robot_friction"):
            if getattr(self, name) is not None:
                checks.real(name, getattr(self, name), 0.0, what="or None: the physics' default")

    def friction(self, kind: str) -> float:
        """Sliding friction in effect for "wall" (robot-wall) or "robot" (robot-robot) contacts."""
        value = getattr(self, f"{kind}_friction")
        return (
            (WALL_FRICTION if kind == "wall" else ROBOT_FRICTION)[self.physics]
            if value is None
            else float(value)
        )

    @property
    def n_robots(self) -> int:
        return self.n_predators + self.n_prey

    @property
    def min_arena_side(self) -> float:
        """Smallest side (m) in which random start placement always succeeds.

        The robots' start exclusion disks (diameter: the start gap) may fill at
        most START_DENSITY of the start region (rejection sampling jams near
        0.55), and the region is at least two gaps wide. Measured limits
        (1,000 seeds) lie 0.06-0.09 m below this bound.
        """
        gap = 2 * ROBOT_RADIUS + self.start_spacing  # centre-to-centre distance at the start
        region = math.sqrt(self.n_robots * math.pi * gap**2 / 4 / START_DENSITY)
        return max(region, 2 * gap) + 2 * (self.wall_margin + ROBOT_RADIUS)

    @property
    def timestep(self) -> float:
        """MuJoCo timestep: one iteration split into n_substeps steps."""
        return self.iteration_time / self.n_substeps

    @property
    def prey_speed(self) -> float:
        return self.predator_speed * self.prey_speed_ratio

    def wheel_speed(self, prey: bool) -> float:
        """Top wheel angular speed (rad/s) of a predator or a prey."""
        return (self.prey_speed if prey else self.predator_speed) / WHEEL_RADIUS

    def robot_names(self) -> list[str]:
        return [f"predator_{i}" for i in range(self.n_predators)] + [f"prey_{j}" for j in range(self.n_prey)]
