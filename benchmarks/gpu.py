"""eval=warp's throughput against nworld, beside the CPU evaluator, and what a paper run would cost.

    python benchmarks/gpu.py [--device cuda] [--nworld 256 1024 4096 16384] [--team-types 2 10]

For each physics and team type: the fast CPU evaluator (mujoco.batch, one
thread, --cpu-sims epochs) in world-iterations per CPU-second, then the
Warp evaluator at each nworld (one process, its default device loop: the
whole iteration on the device, the host sampling and packing each batch) in world-iterations per
wall-second and per CPU-second, with the shares of device, copies and host
and the host's CPU time per world-iteration (which caps one process
whatever the device), until nworld no longer fits in the device's memory
(estimated first). Every timed rollout follows an untimed one of the same
size (kernels loaded, graphs captured). A paper run is 500 x 602 x 10 x
1000 = 3.0e9 world-iterations (docs/scaling.md): GPU-hours from the wall
rate; on Warp's CPU device, core-hours from the CPU-second rate (that
device is this process's one core, and the machine may be shared).
Without a GPU it runs on Warp's CPU device at tiny sizes and says so: those
figures are not GPU figures.

Then the host's work per batch iteration, before (loop=host: the host runs
controllers and scoring, one copy each way per iteration) and after
(loop=device: the whole iteration on the device), at --host-work-nworld
(default 256 and 1,024): kernel launches, host<->device copies, the host's
Python time outside launches and copies, and the launches' own host cost
(an empty launch's, measured); per world-iteration that is what bounds one
process when the device is infinitely fast. On CUDA the device loop replays
a captured graph: 1 launch an iteration (or an epoch).
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np

from cone_mj.control import PredatorNet
from cone_mj.core.layout import CONTROLLER_GENES
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task
from cone_mj.world.config import PHYSICS

# generations x evaluations x epochs x iterations (CONE, team type 2)
PAPER_WORLD_ITERATIONS = 500 * 602 * 10 * 1000
GPU_NWORLD = [256, 512, 1024, 2048, 4096, 8192, 16384]
CPU_DEVICE_NWORLD = [16, 64, 256]  # Warp's CPU device: about 1 ms a world-iteration, so tiny sizes


def versions() -> dict:
    """The versions the numbers depend on, MuJoCo Warp's and Warp's with them."""
    from cone_mj.core.versions import recorded as run_versions
    from cone_mj.evaluate.warp_device import WARP_PACKAGES

    return run_versions(extra=WARP_PACKAGES)


def nets(task, n: int, seed: int = 0) -> PredatorNet:
    genomes = np.random.default_rng(seed).uniform(-1, 1, size=(n, task.n_predators, CONTROLLER_GENES))
    return PredatorNet(genomes)


def cpu_rate(task, sims: int) -> float:
    """The CPU evaluator's world-iterations per CPU-second (process time: one core's work)."""
    ev = Evaluator(task, n_epochs=1)
    seeds, epochs = np.arange(sims, dtype=np.uint64), np.zeros(sims, dtype=int)
    ev.rollout(nets(task, sims), seeds, epochs)  # warm
    t0 = time.process_time()
    res = ev.rollout(nets(task, sims), seeds, epochs)
    return res.iterations / (time.process_time() - t0)


def warp_rate(task, nworld: int, device: str, deterministic: bool = True) -> dict:
    """The Warp evaluator's world-iterations per wall-second at nworld, and where the time went."""
    from cone_mj.evaluate.warp_evaluator import WarpEvaluator

    ev = WarpEvaluator(task, n_epochs=1, device=device, nworld=nworld, deterministic=deterministic)
    seeds, epochs = np.arange(nworld, dtype=np.uint64), np.zeros(nworld, dtype=int)
    # untimed: kernels loaded, graphs captured, buffers allocated
    ev.rollout(nets(task, nworld), seeds, epochs)
    sim = ev.sim(nworld)
    before = dict(sim.seconds)
    wall, cpu = time.perf_counter(), time.process_time()
    res = ev.rollout(nets(task, nworld), seeds, epochs)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    spent = {k: sim.seconds[k] - before[k] for k in before}
    ev.release()
    n = res.iterations
    host_cpu = max(0.0, cpu - spent["device_cpu"] - spent["copies_cpu"])
    return {
        "nworld": nworld,
        "world_iterations": n,
        "seconds": wall,
        "cpu_seconds": cpu,
        "rate": n / wall,
        "rate_per_cpu_second": n / cpu,
        "device_share": spent["device"] / wall,
        "copy_share": spent["copies"] / wall,
        "host_share": max(0.0, wall - spent["device"] - spent["copies"]) / wall,
        "host_cpu_us_per_world_iteration": 1e6 * host_cpu / n,
        "solver_limit_worlds": sim.solver_limit_worlds(),
    }


def host_work(task, nworld: int, device: str, loop: str, launch_s: float) -> dict:
    """The host's work per batch iteration of one timed rollout (after an untimed one) of eval=warp's loop."""
    from cone_mj.evaluate.warp_evaluator import WarpEvaluator
    from cone_mj.evaluate.warp_meter import HostMeter

    ev = WarpEvaluator(task, n_epochs=1, device=device, nworld=nworld, loop=loop)
    seeds, epochs = np.arange(nworld, dtype=np.uint64), np.zeros(nworld, dtype=int)
    ev.rollout(nets(task, nworld), seeds, epochs)
    predators = nets(task, nworld)
    in_loop = {}
    if loop == "device":  # the iterations alone, apart from the batch's set-up (starts, uploads, the results)
        inner = ev._device_loop.loop

        def timed(sim, bufs):
            before, t = sum(meter.seconds.values()), time.perf_counter()
            inner(sim, bufs)
            in_loop["python"] = time.perf_counter() - t - (sum(meter.seconds.values()) - before)

        ev._device_loop.loop = timed
    with HostMeter() as meter:
        wall = time.perf_counter()
        ev.rollout(predators, seeds, epochs)
        wall = time.perf_counter() - wall
    ev.release()
    T = task.iterations
    # the loop's own Python: outside physics, launches, copies
    python = max(0.0, wall - sum(meter.seconds.values()))
    graph_launches = 1 if on_cuda(device) and loop == "device" else meter.launches / T
    host_s = python / T + graph_launches * launch_s
    return {
        "loop": loop,
        "nworld": nworld,
        "iterations": T,
        "launches_per_iteration": meter.launches / T,
        "copies_per_iteration": meter.copies / T,
        "copies_per_batch": meter.copies,
        "copy_counts": meter.counts,
        "python_ms_per_iteration": 1e3 * python / T,
        "launch_us": 1e6 * launch_s,
        "inside_launches_ms_per_iteration": 1e3 * meter.seconds["launches"] / T,
        "inside_physics_ms_per_iteration": 1e3 * meter.seconds["physics"] / T,
        "inside_copies_ms_per_iteration": 1e3 * meter.seconds["copies"] / T,
        "host_us_per_world_iteration": 1e6 * host_s / nworld,
        "python_us_per_world_iteration": 1e6 * python / T / nworld,
        "graph_host_us_per_world_iteration": 1e6 * (python / T + launch_s) / nworld,
        "loop_python_us_per_world_iteration": 1e6 * in_loop["python"] / T / nworld if in_loop else None,
    }


def on_cuda(device: str) -> bool:
    return device != "cpu"


def report_host_work(args, device: str) -> list:
    from cone_mj.evaluate.warp_meter import launch_cost

    launch_s = launch_cost(device)
    print(f"host work per batch iteration (one empty launch costs the host {1e6 * launch_s:.1f} us):")
    out = []
    for physics in args.physics:
        task = get_task(
            "pursuit",
            team_type=2,
            physics=physics,
            arena_side=args.arena_side,
            iterations=args.host_work_iterations,
        )
        for nworld in args.host_work_nworld:
            for loop in ("host", "device"):
                r = host_work(task, nworld, device, loop, launch_s)
                r["physics"] = physics
                out.append(r)
                print(
                    f"  {physics:6s} nworld {nworld:5d} loop={loop:6s}: {r['launches_per_iteration']:.0f} "
                    "launches, "
                    f"{r['copies_per_iteration']:.2f} copies ({r['copies_per_batch']} a batch), the loop's "
                    "Python "
                    f"{r['python_ms_per_iteration']:.2f} ms an iteration (MuJoCo Warp's calls "
                    f"{r['inside_physics_ms_per_iteration']:.0f} ms): host "
                    f"{r['host_us_per_world_iteration']:.2f}"
                    f" us a world-iteration with the launches ({r['python_us_per_world_iteration']:.3f} "
                    "Python "
                    f"alone with the set-up; {r['graph_host_us_per_world_iteration']:.3f} with one graph "
                    "launch "
                    f"an iteration"
                    + (
                        ""
                        if r["loop_python_us_per_world_iteration"] is None
                        else f"; the iterations' Python alone {r['loop_python_us_per_world_iteration']:.4f}"
                    )
                    + ")",
                    flush=True,
                )
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--device", default=None, help="cpu, cuda or cuda:N (default: cuda when Warp sees a GPU, else cpu)"
    )
    p.add_argument(
        "--nworld",
        type=int,
        nargs="+",
        default=None,
        help=f"default {GPU_NWORLD} on a GPU, {CPU_DEVICE_NWORLD} on Warp's CPU device",
    )
    p.add_argument("--physics", nargs="+", default=list(PHYSICS), choices=PHYSICS)
    p.add_argument("--team-types", type=int, nargs="+", default=[2, 10])
    p.add_argument(
        "--iterations",
        type=int,
        default=None,
        help="iterations per timed rollout (default 50 on a GPU, 20 on the CPU device)",
    )
    p.add_argument("--cpu-sims", type=int, default=256, help="epochs in the CPU evaluator's batch")
    p.add_argument(
        "--cpu-iterations", type=int, default=100, help="iterations of the CPU evaluator's timed rollout"
    )
    p.add_argument("--arena-side", type=float, default=10.0)
    p.add_argument(
        "--no-determinism",
        action="store_true",
        help="Warp's non-deterministic mode (the cost of eval=warp's deterministic contacts and sums)",
    )
    p.add_argument(
        "--host-work-nworld",
        type=int,
        nargs="*",
        default=None,
        help="default 256 1024 (--nworld's sizes when given); none: skip the host-work table",
    )
    p.add_argument("--host-work-iterations", type=int, default=5, help="iterations of each host-work rollout")
    p.add_argument(
        "--host-work-only", action="store_true", help="only the host-work table (no throughput rows)"
    )
    p.add_argument("--out", default=None, help="default benchmarks/results/gpu_<cuda|cpu_device>.json")
    args = p.parse_args(argv)

    from cone_mj.core.checks import CheckError
    from cone_mj.evaluate.warp_device import check_nworld, resolve_device
    from cone_mj.evaluate.warp_import import import_warp
    from cone_mj.world.builder import build

    wp, _ = import_warp()
    device = resolve_device(args.device or ("cuda" if wp.get_cuda_device_count() else "cpu"))
    on_gpu = device != "cpu"
    sizes = args.nworld or (GPU_NWORLD if on_gpu else CPU_DEVICE_NWORLD)
    iterations = args.iterations or (50 if on_gpu else 20)
    if on_gpu:
        print(f"device {device}: {wp.get_device(device).name}")
    else:
        print(
            "no GPU: Warp's CPU device at tiny sizes; these figures check the path, they do not measure a GPU"
        )
    rows = []
    for physics in [] if args.host_work_only else args.physics:
        for team_type in args.team_types:
            task = get_task(
                "pursuit",
                team_type=team_type,
                physics=physics,
                arena_side=args.arena_side,
                iterations=iterations,
            )
            cpu = cpu_rate(
                get_task(
                    "pursuit",
                    team_type=team_type,
                    physics=physics,
                    arena_side=args.arena_side,
                    iterations=args.cpu_iterations,
                ),
                args.cpu_sims,
            )
            cpu_hours = PAPER_WORLD_ITERATIONS / cpu / 3600
            print(
                f"{physics} team type {team_type}: CPU evaluator {cpu:,.0f} world-iterations/s per core "
                f"({args.cpu_sims} epochs x {args.cpu_iterations} iterations in one mujoco.batch): a paper "
                "run "
                f"{cpu_hours:,.0f} core-hours",
                flush=True,
            )
            row = {
                "physics": physics,
                "team_type": team_type,
                "iterations": iterations,
                "cpu_rate_per_core": cpu,
                "cpu_core_hours_paper_run": cpu_hours,
                "warp": [],
                "stopped": None,
            }
            model, _ = build(task.world)
            for nworld in sizes:
                try:
                    need = check_nworld(model, nworld, task.world.n_robots, device)
                except CheckError as e:
                    row["stopped"] = str(e)
                    print(f"  nworld {nworld}: stops here: {e}")
                    break
                r = warp_rate(task, nworld, device, deterministic=not args.no_determinism)
                r["estimated_bytes"] = need
                # a GPU's rate is per wall-second; Warp's CPU device is this process's one core, per
                # CPU-second (the CPU evaluator's clock: on a shared machine wall time counts the other jobs
                # too)
                rate = r["rate"] if on_gpu else r["rate_per_cpu_second"]
                r["device_hours_paper_run"] = PAPER_WORLD_ITERATIONS / rate / 3600
                r["cores_equivalent"] = rate / cpu
                row["warp"].append(r)
                print(
                    f"  nworld {nworld:6d}: {r['rate']:9,.0f} world-iterations/s wall, "
                    f"{r['rate_per_cpu_second']:9,.0f}"
                    f" per CPU-second ({r['cores_equivalent']:.2f} CPU evaluator cores; wall: device "
                    f"{r['device_share']:.0%}, copies {r['copy_share']:.0%}, host {r['host_share']:.0%}; "
                    "host "
                    f"{r['host_cpu_us_per_world_iteration']:.1f} CPU-us a world-iteration; "
                    f"~{need / 1e6:,.0f} MB)"
                    f": a paper run {r['device_hours_paper_run']:,.0f} {'GPU' if on_gpu else 'core'}-hours",
                    flush=True,
                )
            rows.append(row)
    for row in rows:
        if not row["warp"]:
            continue
        b = max(row["warp"], key=lambda w: w["cores_equivalent"])
        hours = b["device_hours_paper_run"]
        # a run holds the device and one host core for its hours; on Warp's CPU device both are that one core
        held = (
            f"{hours:,.0f} GPU-hours + {hours:,.0f} host core-hours" if on_gpu else f"{hours:,.0f} core-hours"
        )
        print(
            f"paper run, {row['physics']} team type {row['team_type']}: Warp at nworld {b['nworld']} {held}; "
            "the "
            f"CPU evaluator {row['cpu_core_hours_paper_run']:,.0f} core-hours; one {device} = "
            f"{b['cores_equivalent']:.2f} CPU cores; the host's own work (outside the device and the copies) "
            "caps one process at "
            f"{1e6 / max(b['host_cpu_us_per_world_iteration'], 1e-9):,.0f} world-iterations/s"
        )
        row["best"] = {
            "nworld": b["nworld"],
            "device_hours_paper_run": hours,
            "cores_equivalent": b["cores_equivalent"],
            "host_cap_world_iterations_per_s": 1e6 / max(b["host_cpu_us_per_world_iteration"], 1e-9),
        }
    if args.host_work_nworld is None:
        args.host_work_nworld = args.nworld or [256, 1024]
    work = report_host_work(args, device) if args.host_work_nworld else []
    out = Path(args.out or f"benchmarks/results/gpu_{'cuda' if on_gpu else 'cpu_device'}.json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(
        json.dumps(
            {
                "device": device,
                "gpu": on_gpu,
                "machine": platform.machine(),
                "paper_world_iterations": PAPER_WORLD_ITERATIONS,
                "config": vars(args),
                "versions": versions(),
                "rows": rows,
                "host_work": work,
            },
            indent=1,
        )
        + "\n"
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
