"""Roll out B epochs at once on mujoco.batch: the fast evaluator's engine.

Each simulation is one epoch, fixed by its own seed sequence (start positions
and controller noise), so results never depend on batching or workers.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cone_mj.core.seeds import epoch_streams, prey_noise_seeds
from cone_mj.tasks.behaviour import SwitchCounter, make_labeller
from cone_mj.tasks.fitness import Scorer
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world import iteration
from cone_mj.world.sim import BatchSim
from cone_mj.world.world import World

TRACE_FIELDS = ("ir", "light", "pose", "command", "touching", "captured", "qpos")


@dataclasses.dataclass
class EpochResults:
    """Per-simulation outcome of a batch of epochs."""

    fitness: np.ndarray  # (B, n_pred) per-predator epoch fitness
    capture: np.ndarray  # (B,) capture score (before the idle penalty and the approach term)
    capture_time: np.ndarray  # (B,) first capture iteration (end_on_capture tasks), -1 if none
    switches: np.ndarray  # (B, n_pred)
    possible: np.ndarray  # (B, n_pred)
    label_counts: np.ndarray  # (B, n_pred, n_labels)
    iterations: int  # simulated robot-world iterations (sum over simulations)
    trace: dict | None = None  # field -> (T, B, ...) when requested


def run_epochs(
    world: World,
    task: TaskSpec,
    predators,
    prey,
    seeds: np.ndarray,
    epochs: np.ndarray,
    *,
    trace: bool = False,
    nthread: int = 1,
    labeller=None,
    make_sim=None,
) -> EpochResults:
    """Simulate epoch `epochs[b]` of evaluation seed `seeds[b]` for every b, in one batch.

    make_sim(n_sims): the batch to run on (default a mujoco.batch BatchSim; eval=warp passes its WarpSim).
    """
    labeller = make_labeller(labeller)
    n_sims, npred = len(seeds), task.n_predators
    if len(seeds) != len(epochs):
        raise ValueError(f"{len(seeds)} seeds for {len(epochs)} epochs: give one seed per epoch")
    streams = [epoch_streams(s, e) for s, e in zip(seeds, epochs, strict=True)]
    starts = np.stack([world.sample_starts(rng) for rng, _ in streams])
    noise_seeds = np.array([n for _, n in streams], dtype=np.uint64)
    sim = BatchSim(world.model, n_sims, nthread=nthread) if make_sim is None else make_sim(n_sims)
    world.place(sim, starts)
    predators.reset(noise_seeds)
    prey.reset(prey_noise_seeds(noise_seeds))
    scorer = Scorer(task, n_sims)
    counter = SwitchCounter((n_sims, npred), len(labeller.labels))
    rec = {f: [] for f in TRACE_FIELDS} if trace else None
    obs = world.observe(sim)
    steps = 0
    for t in range(task.iterations):
        live = ~scorer.done
        ids = None if live.all() else np.flatnonzero(live)
        pred_cmd, prey_cmd = predators.act(obs, t), prey.act(obs, t)
        start = iteration.begin(world, sim, pred_cmd, prey_cmd)
        sim.step(world.cfg.n_substeps, ids)
        info = iteration.finish(world, sim, start, task.rule, task.k, task.capture_eps, ids)
        counter.update(labeller.classify(pred_cmd, obs.light), None if ids is None else live)
        scorer.update(t, info.captured, info.moved, info.proximity if task.approach_weight > 0 else None)
        steps += int(live.sum())
        if rec is not None:
            for f, v in (
                ("ir", obs.ir),
                ("light", obs.light),
                ("pose", obs.pose),
                ("command", np.concatenate([pred_cmd, prey_cmd], axis=1)),
                ("touching", info.touching),
                ("captured", info.captured),
                ("qpos", sim.qpos),
            ):
                rec[f].append(np.array(v, copy=True))
        obs = world.observe(sim)
        if scorer.done.all():
            break
    return EpochResults(
        fitness=scorer.per_predator,
        capture=scorer.capture.copy(),
        capture_time=scorer.capture_time.copy(),
        switches=counter.switches,
        possible=counter.possible,
        label_counts=counter.counts,
        iterations=steps,
        trace=None if rec is None else {f: np.stack(v) for f, v in rec.items()},
    )
