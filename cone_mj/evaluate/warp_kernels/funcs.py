"""Warp device functions, one per host rule: IR and light readings, poses, the nets, the prey, labels, noise.

Each mirrors one host function (named in its docstring) in float32, apart
from the counter-based noise, which is the same uint64 hash as world/noise.py.
"""

# ruff: noqa: UP018  (Warp: a variable a loop changes is declared with its type, float(0.0) / int(0))

from __future__ import annotations

import math

from cone_mj.core.layout import N_HIDDEN, N_INPUTS, N_IR, N_LIGHT, PREY_HIDDEN
from cone_mj.evaluate.warp_import import import_warp
from cone_mj.world.config import ROBOT_RADIUS

wp, _ = import_warp()

TWO_PI = wp.constant(2.0 * math.pi)
SURFACE = wp.constant(2.0 * ROBOT_RADIUS)  # centre distance at which two shells touch
NIR, NLIGHT, NHID, NIN, PHID = (wp.constant(v) for v in (N_IR, N_LIGHT, N_HIDDEN, N_INPUTS, PREY_HIDDEN))
M1 = wp.constant(wp.uint64(0xBF58476D1CE4E5B9))
M2 = wp.constant(wp.uint64(0x94D049BB133111EB))
GOLD = wp.constant(wp.uint64(0x9E3779B97F4A7C15))
vec_hidden = wp.types.vector(length=N_HIDDEN, dtype=wp.float32)
vec_prey = wp.types.vector(length=PREY_HIDDEN, dtype=wp.float32)
IDLE, FORWARD, ARC, SPIN, REVERSE = (wp.constant(v) for v in range(5))  # tasks.behaviour.LABELS


@wp.func
def wrap(a: float) -> float:
    """sensors.wrap_angle: into [-pi, pi)."""
    y = a + wp.pi
    y = y - TWO_PI * wp.floor(y / TWO_PI)
    return y - wp.pi


@wp.func
def closeness(d: float, rng: float) -> float:
    """sensors.closeness / ir_readings: 1 - d/r within range (d clipped at 0), else 0."""
    if d < rng:
        return 1.0 - wp.max(d, 0.0) / rng
    return 0.0


@wp.func
def ir_value(d: float, rng: float) -> float:
    """sensors.ir_readings of one rangefinder distance (-1: nothing hit)."""
    if d >= 0.0:
        return closeness(d, rng)
    return 0.0


@wp.func
def pose(qpos: wp.array2d(dtype=wp.float32), b: int, adr: int, free: int) -> wp.vec3:
    """pose.FreePose.read / PlanarPose.read of one robot: x, y, heading."""
    if free == 1:
        w = qpos[b, adr + 3]
        x = qpos[b, adr + 4]
        y = qpos[b, adr + 5]
        z = qpos[b, adr + 6]
        yaw = wp.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        return wp.vec3(qpos[b, adr], qpos[b, adr + 1], yaw)
    return wp.vec3(qpos[b, adr], qpos[b, adr + 1], wrap(qpos[b, adr + 2]))


@wp.func
def light_value(
    p: wp.vec3, prey_x: float, prey_y: float, angle: float, half_aperture: float, rng: float
) -> float:
    """sensors.light_readings of one prey at one sensor: closeness inside the aperture, else 0."""
    dx = prey_x - p[0]
    dy = prey_y - p[1]
    off = wrap(wrap(wp.atan2(dy, dx) - p[2]) - angle)
    if wp.abs(off) <= half_aperture:
        return closeness(wp.sqrt(dx * dx + dy * dy) - SURFACE, rng)
    return 0.0


@wp.func
def sigmoid(x: float) -> float:
    """nets.sigmoid: 0.5 (1 + tanh(x / 2))."""
    return 0.5 * (1.0 + wp.tanh(0.5 * x))


@wp.func
def predator_net(
    genomes: wp.array4d(dtype=wp.float32),
    hidden: wp.array3d(dtype=wp.float32),
    ir: wp.array3d(dtype=wp.float32),
    light: wp.array3d(dtype=wp.float32),
    b: int,
    i: int,
) -> wp.vec2:
    """nets.PredatorNet.act of predator i: the new hidden state (written back) and the 2 wheel outputs."""
    h = vec_hidden()
    for k in range(NHID):
        s = float(0.0)
        for j in range(NIR):
            s += genomes[b, i, k, j] * ir[b, i, j]
        for j in range(NLIGHT):
            s += genomes[b, i, k, NIR + j] * light[b, i, j]
        for j in range(NHID):
            s += genomes[b, i, k, NIR + NLIGHT + j] * hidden[b, i, j]
        h[k] = sigmoid(s)
    out0 = float(0.0)
    out1 = float(0.0)
    for k in range(NHID):
        hidden[b, i, k] = h[k]
        out0 += genomes[b, i, k, NIN] * h[k]
        out1 += genomes[b, i, k, NIN + 1] * h[k]
    return wp.vec2(wp.tanh(0.5 * out0), wp.tanh(0.5 * out1))  # 2 sigmoid(z) - 1


@wp.func
def prey_net(
    weights: wp.array3d(dtype=wp.float32), ir: wp.array3d(dtype=wp.float32), w: int, b: int, r: int
) -> wp.vec2:
    """nets.PreyNet.act with net w (0: one net shared by every world, b: batched nets): 8 IR -> 5 sigmoid ->
    2 sigmoid, times 2 minus 1. Neuron k is weights[w, k]: N_IR input weights, then its 2 output weights."""
    h = vec_prey()
    for k in range(PHID):
        s = float(0.0)
        for j in range(NIR):
            s += weights[w, k, j] * ir[b, r, j]
        h[k] = sigmoid(s)
    o0 = float(0.0)
    o1 = float(0.0)
    for k in range(PHID):
        o0 += weights[w, k, NIR] * h[k]
        o1 += weights[w, k, NIR + 1] * h[k]
    return wp.vec2(2.0 * sigmoid(o0) - 1.0, 2.0 * sigmoid(o1) - 1.0)


@wp.func
def mix(x: wp.uint64) -> wp.uint64:
    """noise._mix: the splitmix64 finaliser."""
    x = x ^ (x >> wp.uint64(30))
    x = x * M1
    x = x ^ (x >> wp.uint64(27))
    x = x * M2
    return x ^ (x >> wp.uint64(31))


@wp.func
def uniform(seed: wp.uint64, c0: int, c1: int, c2: int) -> float:
    """noise.uniform(seed, c0, c1, c2): the same 53-bit draw, rounded to float32 at the end."""
    x = mix(seed * GOLD + wp.uint64(c0) + GOLD)
    x = mix(x * GOLD + wp.uint64(c1) + GOLD)
    x = mix(x * GOLD + wp.uint64(c2) + GOLD)
    x = mix(x)
    return float(wp.float64(x >> wp.uint64(11)) * wp.float64(1.0 / 9007199254740992.0))


@wp.func
def braitenberg(
    weights: wp.array2d(dtype=wp.float32),
    front0: int,
    front1: int,
    jitter: float,
    ir: wp.array3d(dtype=wp.float32),
    seed: wp.uint64,
    b: int,
    r: int,
    j: int,
    t: int,
) -> wp.vec2:
    """braitenberg.BraitenbergPrey.act of prey j (robot r): steer away, flee forward, turn out of a head-on
    jam."""
    left = float(0.0)
    right = float(0.0)
    rear = float(0.0)
    for s in range(NIR):
        left += ir[b, r, s] * weights[0, s]
        right += ir[b, r, s] * weights[1, s]
        rear += ir[b, r, s] * weights[2, s]
    base = 1.0 - 0.5 * wp.max(left, right) + 0.5 * rear
    noise = jitter * (uniform(seed, t, j, 1) - 0.5)
    c0 = base + left - right + noise
    c1 = base + right - left - noise
    if wp.min(ir[b, r, front0], ir[b, r, front1]) > 0.5:
        sign = 1.0
        if uniform(seed, t / 10, j, 2) < 0.5:
            sign = -1.0
        c0 = sign
        c1 = -sign
    return wp.vec2(wp.clamp(c0, -1.0, 1.0), wp.clamp(c1, -1.0, 1.0))


@wp.func
def motor_label(c: wp.vec2, idle: float, arc: float) -> int:
    """behaviour.MotorLabeller.classify of one predator's wheel commands (later rules override earlier
    ones)."""
    v = (c[0] + c[1]) / 2.0
    w = (c[0] - c[1]) / 2.0
    turn = wp.abs(w)
    label = FORWARD
    if v > 0.0 and turn > arc * v:
        label = ARC
    if v < 0.0:
        label = REVERSE
    if turn >= wp.abs(v) and turn > 0.0:
        label = SPIN
    if wp.abs(c[0]) < idle and wp.abs(c[1]) < idle:
        label = IDLE
    return label
