"""The device loop's kernels: act (readings, controllers, prey, labels, wheel commands), score (captures,
fitness, idle), advance (the iteration counter) and gather (one row of results per world, downloaded once per
batch).

Every kernel reads and writes device arrays only, so an iteration launches
them with no host copy, and on CUDA one graph replays it.
"""

# ruff: noqa: UP018  (Warp: a variable a loop changes is declared with its type, float(0.0) / int(0))

from __future__ import annotations

from cone_mj.evaluate.warp_import import import_warp
from cone_mj.evaluate.warp_kernels.funcs import (
    NIR,
    NLIGHT,
    SURFACE,
    braitenberg,
    closeness,
    ir_value,
    light_value,
    motor_label,
    pose,
    predator_net,
    prey_net,
)
from cone_mj.evaluate.warp_kernels.policies import LABEL_MOTOR, PRED_NET, SALT, heuristic, sensory_label

wp, _ = import_warp()

COLLISION, CONTACT_K, IMMOBILIZED = 0, 1, 2  # world.capture.RULES
PREY_NET, PREY_BRAITENBERG = 0, 1
KTH, CLOSEST_K = 0, 1  # tasks.spec.APPROACH_RULES
f32a, i32a = wp.array(dtype=wp.float32), wp.array(dtype=wp.int32)
f32a2, f32a3, i32a2, i32a3 = (
    wp.array2d(dtype=wp.float32),
    wp.array3d(dtype=wp.float32),
    wp.array2d(dtype=wp.int32),
    wp.array3d(dtype=wp.int32),
)


@wp.kernel
def act(
    qpos: f32a2,
    sensordata: f32a2,
    ctrl: f32a2,
    qpos_adr: i32a,
    ir_adr: i32a2,
    ctrl_idx: i32a2,
    top: f32a,
    free: int,
    npred: int,
    nprey: int,
    rng: float,
    half_aperture: float,
    light_angles: f32a,
    pred_kind: int,
    heuristic_range: float,
    wall_threshold: float,
    arrive: float,
    ir_angles: f32a,
    ir_front: i32a,
    genomes: wp.array4d(dtype=wp.float32),
    hidden: f32a3,
    prey_kind: int,
    prey_weights: f32a3,
    prey_batched: int,
    brait: f32a2,
    front0: int,
    front1: int,
    jitter: float,
    prey_seeds: wp.array(dtype=wp.uint64),
    clock: i32a,
    label_kind: int,
    idle: float,
    label_param: float,
    light_front: i32a,
    done: i32a,
    prev: i32a2,
    counts: i32a3,
    switches: i32a2,
    possible: i32a2,
    ir: f32a3,
    light: f32a3,
    command: f32a3,
    start_xy: f32a3,
):
    """One robot of one world: its readings, its controller's commands into ctrl, and (predators) its
    label. hidden: the predators' controller state (the net's hidden layer, or the heuristic's state);
    label_param: the motor labeller's arc or the sensory labeller's turn."""
    b, r = wp.tid()
    t = clock[0]
    p = pose(qpos, b, qpos_adr[r], free)
    start_xy[b, r, 0] = p[0]
    start_xy[b, r, 1] = p[1]
    for s in range(NIR):
        ir[b, r, s] = ir_value(sensordata[b, ir_adr[r, s]], rng)
    c = wp.vec2(0.0, 0.0)
    if r < npred:
        for s in range(NLIGHT):
            best = float(0.0)
            for j in range(nprey):
                q = pose(qpos, b, qpos_adr[npred + j], free)
                best = wp.max(best, light_value(p, q[0], q[1], light_angles[s], half_aperture, rng))
            light[b, r, s] = best
        if pred_kind == PRED_NET:
            c = predator_net(genomes, hidden, ir, light, b, r)
        else:
            seed = prey_seeds[b] ^ SALT
            c = heuristic(
                qpos,
                qpos_adr,
                free,
                npred,
                nprey,
                hidden,
                ir,
                p,
                seed,
                t,
                b,
                r,
                heuristic_range,
                wall_threshold,
                arrive,
                ir_angles,
                ir_front,
            )
        label = int(0)
        if label_kind == LABEL_MOTOR:
            label = motor_label(c, idle, label_param)
        else:
            label = sensory_label(c, light, b, r, idle, label_param, light_front)
        live = 1 - done[b]
        counts[b, r, label] += live
        if t > 0:
            if label != prev[b, r]:
                switches[b, r] += live
            possible[b, r] += live
        prev[b, r] = label
    elif prey_kind == PREY_NET:
        c = prey_net(prey_weights, ir, b * prey_batched, b, r)
    else:
        c = braitenberg(brait, front0, front1, jitter, ir, prey_seeds[b], b, r, r - npred, t)
    command[b, r, 0] = c[0]
    command[b, r, 1] = c[1]
    ctrl[b, ctrl_idx[r, 0]] = wp.clamp(c[0], -1.0, 1.0) * top[r]
    ctrl[b, ctrl_idx[r, 1]] = wp.clamp(c[1], -1.0, 1.0) * top[r]


@wp.func
def approach_term(proximity: f32a2, b: int, n: int, k: int, rule: int) -> float:
    """fitness.approach_term of one world: the k-th largest closeness, or the mean of the k largest."""
    kth = wp.min(k, n) - 1
    total = float(0.0)
    value = float(0.0)
    for i in range(n):
        rank = int(0)  # predators ahead of i (larger, or equal and earlier): a stable sort without an array
        for j in range(n):
            if proximity[b, j] > proximity[b, i] or (proximity[b, j] == proximity[b, i] and j < i):
                rank += 1
        if rank <= kth:
            total += proximity[b, i]
        if rank == kth:
            value = proximity[b, i]
    if rule == CLOSEST_K:
        return total / float(kth + 1)
    return value


@wp.kernel
def score(
    qpos: f32a2,
    sensordata: f32a2,
    qpos_adr: i32a,
    contact_adr: i32a2,
    free: int,
    npred: int,
    nprey: int,
    start_xy: f32a3,
    clock: i32a,
    iterations: int,
    rule: int,
    k: int,
    eps: float,
    end_on_capture: int,
    idle_exclusion: int,
    idle_eps: float,
    approach_weight: float,
    approach_rule: int,
    rng: float,
    proximity: f32a2,
    done: i32a,
    capture: wp.array(dtype=wp.float64),
    approach: wp.array(dtype=wp.float64),
    idle_count: i32a2,
    capture_time: i32a,
    steps: i32a,
):
    """One world after its step and sensing pass: capture decisions, the capture and approach terms, idle,
    done."""
    b = wp.tid()
    t = clock[0]
    live = done[b] == 0
    caught = int(0)
    for j in range(nprey):
        q = pose(qpos, b, qpos_adr[npred + j], free)
        moved = wp.length(wp.vec2(q[0] - start_xy[b, npred + j, 0], q[1] - start_xy[b, npred + j, 1]))
        touch = int(0)
        for i in range(npred):
            if sensordata[b, contact_adr[i, j]] < 0.0:
                touch += 1
        if rule == COLLISION:
            caught += int(touch >= 1)
        elif rule == CONTACT_K:
            caught += int(touch >= k)
        else:
            caught += int(touch >= k and moved < eps)
    for i in range(npred):
        p = pose(qpos, b, qpos_adr[i], free)
        near = float(0.0)
        for j in range(nprey):
            q = pose(qpos, b, qpos_adr[npred + j], free)
            near = wp.max(near, closeness(wp.length(wp.vec2(q[0] - p[0], q[1] - p[1])) - SURFACE, rng))
        proximity[b, i] = near
        moved = wp.length(wp.vec2(p[0] - start_xy[b, i, 0], p[1] - start_xy[b, i, 1]))
        if idle_exclusion == 1 and live and moved < idle_eps:
            idle_count[b, i] += 1
    if live:
        steps[b] += 1
        if end_on_capture == 1:
            if caught > 0:
                capture[b] += wp.float64(iterations - t - 1)
                capture_time[b] = t
        else:
            capture[b] += wp.float64(caught)
        if approach_weight > 0.0:
            approach[b] += wp.float64(approach_weight * approach_term(proximity, b, npred, k, approach_rule))
    if (end_on_capture == 1 and caught > 0) or t + 1 >= iterations:
        done[b] = 1


@wp.kernel
def advance(clock: i32a, iterations: int, going: i32a):
    """The next iteration (a device counter, so a captured graph replays unchanged); going: 0 after the
    last."""
    clock[0] = clock[0] + 1
    going[0] = int(clock[0] < iterations)


@wp.kernel
def gather(
    npred: int,
    nlabels: int,
    idle_exclusion: int,
    capture: wp.array(dtype=wp.float64),
    approach: wp.array(dtype=wp.float64),
    idle_count: i32a2,
    capture_time: i32a,
    switches: i32a2,
    possible: i32a2,
    counts: i32a3,
    steps: i32a,
    overflow: i32a,
    out: wp.array2d(dtype=wp.float64),
):
    """One world's results in one row: fitness (n), capture, capture time, switches (n), possible (n),
    label counts (n x labels), steps, overflow flags (ints are exact in float64)."""
    b = wp.tid()
    team = capture[b] + approach[b]
    col = int(0)
    for i in range(npred):
        fit = team
        if idle_exclusion == 1:
            fit = team - wp.float64(idle_count[b, i])
        out[b, col] = fit
        col += 1
    out[b, col] = capture[b]
    out[b, col + 1] = wp.float64(capture_time[b])
    col += 2
    for i in range(npred):
        out[b, col] = wp.float64(switches[b, i])
        out[b, col + npred] = wp.float64(possible[b, i])
        col += 1
    col += npred
    for i in range(npred):
        for s in range(nlabels):
            out[b, col] = wp.float64(counts[b, i, s])
            col += 1
    out[b, col] = wp.float64(steps[b])
    out[b, col + 1] = wp.float64(overflow[b])
