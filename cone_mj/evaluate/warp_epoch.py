"""eval=warp's device loop: a batch of epochs with readings, commands and scores on the device throughout.

Per batch the host uploads the start poses, the prey's noise seeds and the
genotypes (the predators' nets, batched prey nets) packed in one array (1 copy
up; warp_buffers.Staging) and downloads one array of results (1 copy down);
an iteration launches act, the substeps, the sensing pass, score and advance
with no copy, and on CUDA replays them as one captured graph (the whole
epoch as one graph where Warp has capture_while). The predators are evolved
nets or the heuristic (no genotypes to upload), the prey the evolved net
(shared, or batched: one net a world, uploaded with the batch) or the
Braitenberg prey, the labeller the motor or the sensory one. Other policies
and traces run the host loop (rollout.run_epochs) instead.
"""

from __future__ import annotations

import numpy as np

from cone_mj.control import PredatorNet
from cone_mj.core.layout import CONTROLLER_GENES, PREY_HIDDEN, PREY_NEURON_GENES
from cone_mj.core.seeds import epoch_streams, prey_noise_seeds
from cone_mj.evaluate.rollout import EpochResults
from cone_mj.evaluate.warp_buffers import Buffers, allocate_buffers, read_results, reset_buffers
from cone_mj.evaluate.warp_import import import_warp
from cone_mj.evaluate.warp_kernels import kernels as K
from cone_mj.evaluate.warp_kernels.policy_args import PolicyArgs, batched, pack_prey, supported
from cone_mj.tasks.behaviour import make_labeller
from cone_mj.world import sensors

wp, mjw = import_warp()
RULES = {"collision": K.COLLISION, "contact_k": K.CONTACT_K, "immobilized": K.IMMOBILIZED}
APPROACH = {"kth": K.KTH, "closest_k": K.CLOSEST_K}


def supports(predators, prey, labeller, trace: bool = False) -> bool:
    """Whether the device loop has kernels for these policies (else eval=warp runs the host loop)."""
    return not trace and supported(predators, prey, make_labeller(labeller))


def check_batched_prey(prey, n: int) -> None:
    """One line (ValueError) for batched prey nets the device cannot take for n epochs, before any upload."""
    if len(prey.w_hidden) != n:
        raise ValueError(
            f"batched prey nets of {len(prey.w_hidden)} worlds are not allowed for a batch of {n} epochs: "
            "give one prey net per epoch"
        )
    bad = sum(int(np.count_nonzero(~np.isfinite(w))) for w in (prey.w_hidden, prey.w_out))
    if bad:
        raise ValueError(
            f"batched prey nets hold {bad} non-finite weights (NaN or inf): eval=warp uploads finite "
            "genotypes only"
        )


def pack_genomes(predators: PredatorNet) -> np.ndarray:
    """(B, n, N_HIDDEN, NEURON_GENES) float32: each neuron's input weights, then its 2 output weights."""
    return np.concatenate([predators.w_in, np.swapaxes(predators.w_out, -1, -2)], axis=-1).astype(np.float32)


class DeviceLoop:
    """Runs batches of epochs of one world, task, prey and labeller on WarpSims, the iteration on the
    device."""

    def __init__(self, world, task, prey, labeller=None, device: str = "cpu", epoch_graph: bool = True):
        self.world, self.task, self.prey = world, task, prey
        self.labeller = make_labeller(labeller)
        self.device, self.epoch_graph = wp.get_device(device), epoch_graph
        self.copies = {"up": 0, "down": 0}  # host<->device copies made by run (the counting test reads them)
        lay, cfg = world.layout, world.cfg
        npred, nprey = cfg.n_predators, cfg.n_prey
        top = np.array([cfg.wheel_speed(prey=n.startswith("prey")) for n in lay.names])
        with wp.ScopedDevice(self.device):  # constants of the evaluator: uploaded once, not per batch
            c = {
                "qpos_adr": lay.qpos_adr,
                "ir_adr": lay.ir_adr,
                "ctrl_idx": lay.ctrl_idx,
                "contact_adr": lay.contact_adr.reshape(npred, nprey),
            }
            self._const = {k: wp.array(np.ascontiguousarray(v, dtype=np.int32)) for k, v in c.items()}
            f32 = {"top": top, "light_angles": sensors.LIGHT_ANGLES}
            self._const.update(
                {k: wp.array(np.ascontiguousarray(v, dtype=np.float32)) for k, v in f32.items()}
            )
        self.policy = PolicyArgs(prey, self.labeller, self.device)
        self._free = int(cfg.physics == "wheels")
        self._buffers: dict[int, Buffers] = {}
        self.use(PredatorNet(np.zeros((1, npred, CONTROLLER_GENES))))

    # -- set-up ----------------------------------------------------------------
    def use(self, predators) -> None:
        """The predator policy the next iterations run (its kind and parameters go to act)."""
        self._predator_args = self.policy.predator_args(predators)

    def buffers(self, n: int) -> Buffers:
        """The device arrays of a batch of n worlds (allocated once per size, zeroed per batch on the
        device)."""
        if n not in self._buffers:
            npred, R, L = self.task.n_predators, self.world.cfg.n_robots, len(self.labeller.labels)
            prey = (PREY_HIDDEN, PREY_NEURON_GENES) if self.policy.prey_batched else None  # one net a world
            nq = self.world.model.nq
            self._buffers[n] = bufs = allocate_buffers(n, npred, R, L, self.device, nq, prey)
            bufs.graph = {}  # captured graphs by predator policy
        return self._buffers[n]

    def start(self, sim, bufs: Buffers, genomes, starts: np.ndarray, prey_seeds: np.ndarray) -> None:
        """Reset every world on the device, upload the starts, seeds and genotypes (predators' and batched
        prey's; None: none) in one copy, sense the start."""
        qpos = np.tile(self.world.model.qpos0, (sim.nsim, 1))
        self.world._pose.write(qpos, starts)
        inputs = {"qpos": qpos, "prey_seeds": prey_seeds}
        if self.policy.prey_batched:
            inputs["prey_weights"] = pack_prey(self.prey)
        if genomes is not None:
            inputs["genomes"] = genomes
        st = bufs.staging
        end = max(st.put(name, values) for name, values in inputs.items())  # the slots up to the last filled
        with wp.ScopedDevice(self.device):
            mjw.reset_data(sim._m, sim._d)
            st.upload(end)
            self.copies["up"] += 1
            wp.copy(sim._d.qpos, st.views["qpos"])  # within the device
            sim._d.qvel.zero_()
            sim._d.ctrl.zero_()
            reset_buffers(bufs)
            sim.device_sense()
        sim._host_state = False  # the device holds the state now; the host mirrors are stale

    # -- the iteration -----------------------------------------------------------
    def act(self, qpos, sensordata, ctrl, bufs: Buffers) -> None:
        c, cfg, P = self._const, self.world.cfg, self.policy
        world = (qpos, sensordata, ctrl, c["qpos_adr"], c["ir_adr"], c["ctrl_idx"], c["top"], self._free)
        sensing = (cfg.n_predators, cfg.n_prey, cfg.sensor_range, cfg.light_aperture / 2, c["light_angles"])
        predators = (*self._predator_args, bufs.genomes, bufs.hidden)
        prey = (P.prey_kind, P.prey_weights(bufs), P.prey_batched, *P.brait_args, bufs.prey_seeds)
        labels = (bufs.clock, *P.label_args, bufs.done, bufs.prev, bufs.counts, bufs.switches, bufs.possible)
        out = (bufs.ir, bufs.light, bufs.command, bufs.start_xy)
        inputs = [*world, *sensing, *predators, *prey, *labels, *out]
        wp.launch(K.act, dim=(qpos.shape[0], cfg.n_robots), device=self.device, inputs=inputs)

    def score(self, qpos, sensordata, bufs: Buffers) -> None:
        c, cfg, task = self._const, self.world.cfg, self.task
        wp.launch(
            K.score,
            dim=qpos.shape[0],
            device=self.device,
            inputs=[
                qpos,
                sensordata,
                c["qpos_adr"],
                c["contact_adr"],
                self._free,
                cfg.n_predators,
                cfg.n_prey,
                bufs.start_xy,
                bufs.clock,
                task.iterations,
                RULES[task.rule],
                task.k,
                task.capture_eps,
                int(task.end_on_capture),
                int(task.idle_exclusion),
                task.idle_eps,
                task.approach_weight,
                APPROACH[task.approach_rule],
                cfg.sensor_range,
                bufs.proximity,
                bufs.done,
                bufs.capture,
                bufs.approach,
                bufs.idle_count,
                bufs.capture_time,
                bufs.steps,
            ],
        )

    def advance(self, bufs: Buffers) -> None:
        wp.launch(K.advance, dim=1, device=self.device, inputs=[bufs.clock, self.task.iterations, bufs.going])

    def iteration(self, sim, bufs: Buffers) -> None:
        """act, the substeps, the sensing pass, score, advance: launches only."""
        d = sim._d
        self.act(d.qpos, d.sensordata, d.ctrl, bufs)
        sim.device_step(self.world.cfg.n_substeps)
        sim.device_sense()
        self.score(d.qpos, d.sensordata, bufs)
        self.advance(bufs)

    def loop(self, sim, bufs: Buffers) -> None:
        """task.iterations iterations: launched one by one, or (CUDA) as a captured graph."""
        T = self.task.iterations
        if not sim.device.is_cuda:
            for _ in range(T):
                self.iteration(sim, bufs)
            return
        with wp.ScopedDevice(sim.device):
            key = self._predator_args[:4]  # launch arguments are part of a graph: one graph per policy
            if key not in bufs.graph:
                bufs.graph[key] = self._capture(sim, bufs)
            kind, graph = bufs.graph[key]
            for _ in range(1 if kind == "epoch" else T):
                wp.capture_launch(graph)

    def _capture(self, sim, bufs: Buffers):
        """("epoch", the whole epoch as one graph) with capture_while, else ("iteration", one iteration's)."""
        if self.epoch_graph and hasattr(wp, "capture_while"):
            try:
                with wp.ScopedCapture() as capture:
                    wp.capture_while(bufs.going, lambda: self.iteration(sim, bufs))
                return "epoch", capture.graph
            except Exception:  # conditional graph nodes need CUDA 12.4 drivers: fall back to one iteration
                pass
        with wp.ScopedCapture() as capture:
            self.iteration(sim, bufs)
        return "iteration", capture.graph

    # -- a batch ---------------------------------------------------------------
    def run(self, sim, predators, seeds: np.ndarray, epochs: np.ndarray) -> EpochResults:
        """Epoch epochs[b] of seed seeds[b] for each b (run_epochs' streams), on the device from start to
        scores."""
        if batched(self.prey):
            check_batched_prey(self.prey, len(seeds))
        streams = [epoch_streams(s, e) for s, e in zip(seeds, epochs, strict=True)]
        starts = np.stack([self.world.sample_starts(rng) for rng, _ in streams])
        noise = np.array([n for _, n in streams], dtype=np.uint64)
        bufs = self.buffers(sim.nsim)
        self.use(predators)
        genomes = pack_genomes(predators) if isinstance(predators, PredatorNet) else None
        self.start(sim, bufs, genomes, starts, prey_noise_seeds(noise))
        self.loop(sim, bufs)
        return self.results(sim, bufs)

    def results(self, sim, bufs: Buffers) -> EpochResults:
        """One download: every world's row of results, split into EpochResults (overflow checked first)."""
        npred, L = self.task.n_predators, len(self.labeller.labels)
        wp.launch(
            K.gather,
            dim=sim.nsim,
            device=self.device,
            inputs=[
                npred,
                L,
                int(self.task.idle_exclusion),
                bufs.capture,
                bufs.approach,
                bufs.idle_count,
                bufs.capture_time,
                bufs.switches,
                bufs.possible,
                bufs.counts,
                bufs.steps,
                sim._d.overflow,
                bufs.out,
            ],
        )
        out = bufs.out.numpy().copy()
        self.copies["down"] += 1
        sim.check_overflow(out[:, -1].astype(np.int64))
        return read_results(out, npred, L)
