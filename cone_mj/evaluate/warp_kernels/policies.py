"""Warp device functions of the policies beyond the evolved nets: the heuristic predator and the sensory
labeller, each mirroring its host class (named in its docstring) in float32 (the noise: the same uint64 hash).

The heuristic's state lives in the controller-state array the nets use for
their hidden layer: wander heading, last known prey x and y, has_last (0/1).
"""

# ruff: noqa: UP018  (Warp: a variable a loop changes is declared with its type, float(0.0) / int(0))

from __future__ import annotations

import math

from cone_mj.core.seeds import PREY_SALT
from cone_mj.evaluate.warp_import import import_warp
from cone_mj.evaluate.warp_kernels.funcs import NIR, NLIGHT, SURFACE, pose, uniform, wrap

wp, _ = import_warp()

PRED_NET, PRED_HEURISTIC = 0, 1  # the predators' policy: PredatorNet, HeuristicPredator
LABEL_MOTOR, LABEL_SENSORY = 0, 1  # the labeller: MotorLabeller, SensoryLabeller
SALT = wp.constant(wp.uint64(int(PREY_SALT)))  # the prey's noise seed is the predators' ^ this
WANDER_SPREAD = wp.constant(2.0 * math.pi / 3.0)  # the heuristic's fresh heading: +-60 deg about away
S_IDLE, S_SEARCH, S_PURSUE, S_ORBIT, S_POSITION = (wp.constant(v) for v in range(5))  # SENSORY_LABELS


@wp.func
def heuristic(
    qpos: wp.array2d(dtype=wp.float32),
    qpos_adr: wp.array(dtype=wp.int32),
    free: int,
    npred: int,
    nprey: int,
    state: wp.array3d(dtype=wp.float32),
    ir: wp.array3d(dtype=wp.float32),
    p: wp.vec3,
    seed: wp.uint64,
    t: int,
    b: int,
    i: int,
    sensor_range: float,
    wall_threshold: float,
    arrive: float,
    ir_angles: wp.array(dtype=wp.float32),
    ir_front: wp.array(dtype=wp.int32),
) -> wp.vec2:
    """heuristic.HeuristicPredator.act of predator i (seed: the epoch's controller noise seed): to the
    nearest prey seen, else its last known position, else the wander heading, turned away from obstacles."""
    if t == 0:  # the host's first act: wander along the heading, no prey known
        state[b, i, 0] = p[2]
        state[b, i, 1] = 0.0
        state[b, i, 2] = 0.0
        state[b, i, 3] = 0.0
    d_near = float(0.0)
    near_x = float(0.0)
    near_y = float(0.0)
    for j in range(nprey):  # the nearest prey, the first of equals (argmin)
        q = pose(qpos, b, qpos_adr[npred + j], free)
        d = wp.length(wp.vec2(q[0] - p[0], q[1] - p[1])) - SURFACE
        if j == 0 or d < d_near:
            d_near = d
            near_x = q[0]
            near_y = q[1]
    seen = d_near < sensor_range
    wander = state[b, i, 0]
    last_x = state[b, i, 1]
    last_y = state[b, i, 2]
    has_last = state[b, i, 3] > 0.5
    if seen:
        last_x = near_x
        last_y = near_y
        has_last = True
    to_x = last_x - p[0]
    to_y = last_y - p[1]
    if wp.length(wp.vec2(to_x, to_y)) < arrive and not seen:
        has_last = False
    front = float(-1.0e30)
    strongest = int(0)
    for s in range(NIR):
        if ir_front[s] == 1:
            front = wp.max(front, ir[b, i, s])
        if ir[b, i, s] > ir[b, i, strongest]:  # argmax: the first of equals
            strongest = s
    if front > wall_threshold and not seen:
        u = uniform(seed, t, i, 3)
        wander = wrap(p[2] + ir_angles[strongest] + wp.pi + (u - 0.5) * WANDER_SPREAD)
        has_last = False
    desired = wander
    if has_last:
        desired = wp.atan2(to_y, to_x)
    err = wrap(desired - p[2])
    turn = wp.clamp(2.0 * err / wp.pi, -1.0, 1.0)
    forward = wp.clamp(wp.cos(err), 0.0, 1.0)
    scale = wp.max(1.0, wp.max(wp.abs(forward - turn), wp.abs(forward + turn)))
    state[b, i, 0] = wander
    state[b, i, 1] = last_x
    state[b, i, 2] = last_y
    state[b, i, 3] = wp.where(has_last, 1.0, 0.0)
    return wp.vec2((forward - turn) / scale, (forward + turn) / scale)


@wp.func
def sensory_label(
    c: wp.vec2,
    light: wp.array3d(dtype=wp.float32),
    b: int,
    i: int,
    idle: float,
    turn: float,
    light_front: wp.array(dtype=wp.int32),
) -> int:
    """behaviour.SensoryLabeller.classify of predator i's commands and the light readings it decided on."""
    strongest = int(0)
    for s in range(NLIGHT):
        if light[b, i, s] > light[b, i, strongest]:  # argmax: the first of equals
            strongest = s
    sensed = light[b, i, strongest] > 0.0
    label = S_POSITION
    if sensed and light_front[strongest] == 1:
        label = S_PURSUE
    if sensed and wp.abs(c[0] - c[1]) > turn:
        label = S_ORBIT
    if not sensed:
        label = S_SEARCH
    if wp.abs(c[0]) < idle and wp.abs(c[1]) < idle:
        label = S_IDLE
    return label
