"""The evaluator on MuJoCo Warp (eval=warp): the same world, controllers and scoring as Evaluator, float32
physics.

Each chunk (nworld = the chunk) runs on a WarpSim. loop="device" (the
default) keeps the whole iteration on the device (warp_epoch.DeviceLoop:
readings, nets, prey, captures, fitness and labels as kernels held to the
host code); loop="host", and policies it has no kernel for, run the host
code the CPU evaluator runs (run_epochs) around the device's physics. Results
agree with the CPU statistically, not bit for bit (SPEC §11; tests/evaluate/test_warp.py).
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from cone_mj.core.layout import CONTROLLER_GENES
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.evaluate.rollout import EpochResults, run_epochs
from cone_mj.evaluate.warp_device import default_nworld
from cone_mj.evaluate.warp_epoch import DeviceLoop, supports
from cone_mj.evaluate.warp_sim import WarpSim
from cone_mj.tasks.spec import TaskSpec

KEEP_SIMS = 2  # batches of distinct sizes kept allocated (a generation's chunks share one size)
LOOPS = ("device", "host")


class WarpEvaluator(Evaluator):
    """Evaluator whose epochs run nworld at a time on a Warp device (cpu, cuda, cuda:N)."""

    def __init__(
        self,
        task: TaskSpec,
        *,
        n_epochs: int = 10,
        prey=None,
        device: str = "cpu",
        nworld: int | None = None,
        deterministic: bool = True,
        labeller=None,
        loop: str = "device",
    ):
        if loop not in LOOPS:
            raise ValueError(f"loop={loop!r} is not allowed: choose one of {', '.join(LOOPS)}")
        nworld = default_nworld(device) if nworld is None else int(nworld)
        super().__init__(task, n_epochs=n_epochs, prey=prey, max_sims=nworld, labeller=labeller)
        self.device, self.deterministic, self.loop = device, deterministic, loop
        self._sims: OrderedDict[int, WarpSim] = OrderedDict()
        self._device_loop = (
            DeviceLoop(self.world, task, self.prey, labeller, device) if loop == "device" else None
        )

    @classmethod
    def from_factory(cls, factory, **options) -> WarpEvaluator:
        """The Warp twin of factory() for an EvaluatorFactory of kind "team"."""
        if factory.kind != "team":
            raise ValueError(f"eval=warp evaluates predator teams, not kind={factory.kind!r}: use eval=local")
        return cls(factory.spec(), n_epochs=factory.n_epochs, prey=factory.prey, **options)

    def _chunks(self, n_sims: int) -> list[slice]:
        """As few batches as nworld allows, all of one size (each size is a separate allocation on the
        device)."""
        n_chunks = max(1, -(-n_sims // self.max_sims))
        edges = np.linspace(0, n_sims, n_chunks + 1).astype(int)
        return [slice(lo, hi) for lo, hi in zip(edges[:-1], edges[1:], strict=True)]

    def sim(self, n: int) -> WarpSim:
        """A WarpSim of n worlds, kept for the next chunk of that size (the KEEP_SIMS most recent sizes)."""
        sim = self._sims.pop(n, None)
        if sim is None:
            while len(self._sims) >= KEEP_SIMS:
                self._sims.popitem(last=False)
            sim = WarpSim(
                self.world.model,
                n,
                n_robots=self.world.cfg.n_robots,
                device=self.device,
                deterministic=self.deterministic,
            )
        self._sims[n] = sim
        return sim

    def release(self) -> None:
        """Free the device batches (the next chunk allocates again)."""
        self._sims.clear()

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray):
        """Evaluator.evaluate, after one line for a batch the device cannot take (checked before any
        upload)."""
        teams = np.asarray(teams, dtype=np.float64)
        if teams.ndim != 3 or teams.shape[1:] != (self.n_predators, CONTROLLER_GENES):
            raise ValueError(
                f"teams of shape {teams.shape} are not allowed on eval=warp: expected "
                f"(n_teams, {self.n_predators}, {CONTROLLER_GENES})"
            )
        bad = int(np.count_nonzero(~np.isfinite(teams)))
        if bad:
            raise ValueError(
                f"teams hold {bad} non-finite genes (NaN or inf): eval=warp uploads finite genotypes only"
            )
        return super().evaluate(teams, seeds)

    def rollout(self, predators, seeds, epochs, *, trace: bool = False) -> EpochResults:
        """Epoch epochs[b] of evaluation seed seeds[b] for each b, on one WarpSim (the device loop where it
        can)."""
        sim = self.sim(len(seeds))
        if self._device_loop is not None and supports(predators, self.prey, self.labeller, trace):
            return self._device_loop.run(sim, predators, np.asarray(seeds, np.uint64), np.asarray(epochs))
        result = run_epochs(
            self.world,
            self.task,
            predators,
            self.prey,
            np.asarray(seeds, np.uint64),
            np.asarray(epochs),
            trace=trace,
            labeller=self.labeller,
            make_sim=lambda n: sim,
        )
        sim.check_overflow()
        return result
