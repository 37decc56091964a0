"""Assemble any team (n predators, m prey, arena side) from the two MJCF files."""

from __future__ import annotations

import dataclasses
import functools
import math

import mujoco
import numpy as np

from cone_mj.core import paths
from cone_mj.core.layout import N_IR
from cone_mj.core.sensor_layout import IR_ANGLES_DEG, IR_HEIGHT
from cone_mj.world.config import ROBOT_RADIUS, WHEEL_RADIUS, WorldConfig
from cone_mj.world.pose import root_joint

PREDATOR_RGBA = (0.15, 0.25, 0.75, 1.0)
PREY_RGBA = (0.85, 0.15, 0.10, 1.0)
SENSORS_OFF = mujoco.mjtDisableBit.mjDSBL_SENSOR.value
CONTACT_CUTOFF = 0.05  # m, distances beyond this read as the cutoff (above every contact margin)
ROBOT_MJCF = {"wheels": "khepera.xml", "planar": "khepera_planar.xml"}
GRIP_KV = 400.0  # N s/m, planar lateral grip: stiff (0.2 ms for 0.08 kg) so it acts as dry friction
SITE_DECIMALS = 6  # the IR sites' coordinates as the MJCF wrote them by hand: the compiled model is unchanged


@dataclasses.dataclass(frozen=True)
class Layout:
    """Indices into MjData arrays for every robot (predators first, then prey)."""

    names: tuple[str, ...]
    qpos_adr: np.ndarray  # (R,) start of each robot's pose joints in qpos
    dof_adr: np.ndarray  # (R,) start of each robot's pose joints in qvel
    ctrl_idx: np.ndarray  # (R, 2) actuator ids, (left, right)
    ir_adr: np.ndarray  # (R, N_IR) sensordata index of each IR rangefinder
    contact_adr: np.ndarray  # (n_pred, n_prey) sensordata index of predator-prey shell distances
    body_id: np.ndarray  # (R,) root body ids
    shell_geom: np.ndarray  # (R,) collision shell geom ids


def _mjcf_number(x: float) -> str:
    """x rounded to SITE_DECIMALS, as MJCF text (+ 0.0: never "-0.0")."""
    return repr(round(x, SITE_DECIMALS) + 0.0)


# the IR include files are also on disk beside khepera.xml, so the robot files load alone (e.g. in MuJoCo's
# viewer)
GENERATED = (
    "<!-- generated from cone_mj/core/sensor_layout.py by cone_mj.world.builder.ir_includes(); "
    "edit the angles there (tests/world/test_sensor_layout.py keeps this file equal) -->"
)


def ir_includes() -> dict[str, bytes]:
    """The MJCF the robot files include for their IR sensors, from IR_ANGLES_DEG: a site on the body's rim
    facing out per angle (khepera_ir_sites.xml) and its rangefinder (khepera_ir_sensors.xml)."""
    sites, sensors = [], []
    for k, deg in enumerate(IR_ANGLES_DEG):
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        pos = " ".join(map(_mjcf_number, (ROBOT_RADIUS * c, ROBOT_RADIUS * s, IR_HEIGHT)))
        zaxis = " ".join(map(_mjcf_number, (c, s, 0.0)))
        sites.append(f'<site name="ir_{k}" class="ir" pos="{pos}" zaxis="{zaxis}"/>')
        sensors.append(f'<rangefinder name="ir_{k}" site="ir_{k}"/>')
    return {
        name: "\n".join([GENERATED, "<mujoco>", *lines, "</mujoco>", ""]).encode()
        for name, lines in (("khepera_ir_sites.xml", sites), ("khepera_ir_sensors.xml", sensors))
    }


def _robot_spec(cfg: WorldConfig, prey: bool) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(str(paths.mjcf(ROBOT_MJCF[cfg.physics])), include=ir_includes())
    spec.geom("body").rgba = PREY_RGBA if prey else PREDATOR_RGBA
    spec.geom("shell").friction[0] = cfg.friction("robot")
    if not prey:
        spec.delete(spec.geom("marker"))  # only the prey carries the light
    top = cfg.wheel_speed(prey)
    torque = cfg.wheel_torque
    if cfg.physics == "planar":  # each wheel drives with at most its share of the wheels' grip
        torque = min(torque, cfg.push_force / 2 * WHEEL_RADIUS)
    for name in ("left_motor", "right_motor"):
        act = spec.actuator(name)
        act.ctrlrange = [-top, top]
        act.forcerange = [-torque, torque]
        act.gainprm[0] = cfg.wheel_kv
        act.biasprm[2] = -cfg.wheel_kv
    if cfg.physics == "planar":
        grip = spec.actuator("grip")
        grip.forcerange = [-cfg.push_force, cfg.push_force]
        grip.biasprm[2] = -GRIP_KV
    return spec


def _resize_arena(spec: mujoco.MjSpec, side: float) -> None:
    half = side / 2
    wall_t = 0.05  # half thickness
    spec.geom("floor").size = [half, half, 0.05]
    for name, pos, size in (
        ("wall_north", [0, half + wall_t, 0.05], [half + 2 * wall_t, wall_t, 0.05]),
        ("wall_south", [0, -half - wall_t, 0.05], [half + 2 * wall_t, wall_t, 0.05]),
        ("wall_east", [half + wall_t, 0, 0.05], [wall_t, half + 2 * wall_t, 0.05]),
        ("wall_west", [-half - wall_t, 0, 0.05], [wall_t, half + 2 * wall_t, 0.05]),
    ):
        geom = spec.geom(name)
        geom.pos, geom.size = pos, size
    spec.material("floor").texrepeat = [max(side, 1.0), max(side, 1.0)]
    fovy = spec.camera("top").fovy
    spec.camera("top").pos = [0, 0, 1.08 * half / np.tan(np.radians(fovy / 2))]
    spec.camera("oblique").pos = [0, -0.9 * side, 0.8 * side]


def build_spec(cfg: WorldConfig) -> mujoco.MjSpec:
    """The arena with cfg.n_predators predators and cfg.n_prey prey attached."""
    spec = mujoco.MjSpec.from_file(str(paths.mjcf("arena.xml")))
    spec.option.timestep = cfg.timestep
    # Sensors are read once per iteration (Sim.sense), never inside the substeps.
    spec.option.disableflags |= SENSORS_OFF
    _resize_arena(spec, cfg.arena_side)
    for wall in ("wall_north", "wall_south", "wall_east", "wall_west"):
        spec.geom(wall).friction[0] = cfg.friction("wall")
        spec.geom(wall).priority = 1  # robot-wall contacts take the wall's friction, not the larger one
    names = cfg.robot_names()
    for k, name in enumerate(names):
        prey = name.startswith("prey")
        child = _robot_spec(cfg, prey)
        # Compile-time default pose: a row along x; every epoch re-places robots.
        x0 = (k - len(names) / 2) * 0.1
        if cfg.physics == "planar":  # slide x reads the absolute position, as a free joint does
            child.joint("root_x").ref = x0
        frame = spec.worldbody.add_frame(pos=[x0, 0, 0])
        body = frame.attach_body(child.body("robot"), f"{name}/", "")
        body.name = name
    for i in range(cfg.n_predators):
        for j in range(cfg.n_prey):
            # Signed shell distance (< 0: in contact, as the collider decides), a
            # position-stage sensor that needs no collision pass.
            spec.add_sensor(
                name=f"contact/predator_{i}/prey_{j}",
                type=mujoco.mjtSensor.mjSENS_GEOMDIST,
                objtype=mujoco.mjtObj.mjOBJ_GEOM,
                objname=f"predator_{i}/shell",
                reftype=mujoco.mjtObj.mjOBJ_GEOM,
                refname=f"prey_{j}/shell",
                cutoff=CONTACT_CUTOFF,
            )
    return spec


def _layout(model: mujoco.MjModel, cfg: WorldConfig) -> Layout:
    names = tuple(cfg.robot_names())
    jnt = [root_joint(model, cfg.physics, n) for n in names]
    ctrl = [[model.actuator(f"{n}/{side}_motor").id for side in ("left", "right")] for n in names]
    ir = [[model.sensor_adr[model.sensor(f"{n}/ir_{k}").id] for k in range(N_IR)] for n in names]
    contact = [
        [model.sensor_adr[model.sensor(f"contact/predator_{i}/prey_{j}").id] for j in range(cfg.n_prey)]
        for i in range(cfg.n_predators)
    ]
    return Layout(
        names=names,
        qpos_adr=np.array([model.jnt_qposadr[j] for j in jnt]),
        dof_adr=np.array([model.jnt_dofadr[j] for j in jnt]),
        ctrl_idx=np.array(ctrl),
        ir_adr=np.array(ir),
        contact_adr=np.array(contact, dtype=int).reshape(cfg.n_predators, cfg.n_prey),
        body_id=np.array([model.body(n).id for n in names]),
        shell_geom=np.array([model.geom(f"{n}/shell").id for n in names]),
    )


@functools.lru_cache(maxsize=32)
def build(cfg: WorldConfig) -> tuple[mujoco.MjModel, Layout]:
    """Compile the world for cfg (cached: the same cfg gives the same model object)."""
    model = build_spec(cfg).compile()
    return model, _layout(model, cfg)
