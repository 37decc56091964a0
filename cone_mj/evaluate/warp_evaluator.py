"""The evaluator on MuJoCo Warp (eval=warp): the same world, controllers and scoring as Evaluator, float32 physics.

Only the batch differs: run_epochs rolls each chunk out on a WarpSim (nworld
= the chunk) instead of a mujoco.batch BatchSim; starts, controllers, the
sensing pass's readings, captures, fitness and labels are the host code the
CPU evaluator runs. Results agree with it statistically, not bit for bit
(SPEC §11; tests/evaluate/test_warp.py).
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.evaluate.rollout import EpochResults, run_epochs
from cone_mj.evaluate.warp_device import default_nworld
from cone_mj.evaluate.warp_sim import WarpSim
from cone_mj.tasks.spec import TaskSpec

KEEP_SIMS = 2  # batches of distinct sizes kept allocated (a generation's chunks share one size)


class WarpEvaluator(Evaluator):
    """Evaluator whose epochs run nworld at a time on a Warp device (cpu, cuda, cuda:N)."""

    def __init__(self, task: TaskSpec, *, n_epochs: int = 10, prey=None, device: str = "cpu",
                 nworld: int | None = None, deterministic: bool = True, labeller=None):
        nworld = default_nworld(device) if nworld is None else int(nworld)
        super().__init__(task, n_epochs=n_epochs, prey=prey, max_sims=nworld, labeller=labeller)
        self.device, self.deterministic = device, deterministic
        self._sims: OrderedDict[int, WarpSim] = OrderedDict()

    @classmethod
    def from_factory(cls, factory, **options) -> WarpEvaluator:
        """The Warp twin of factory() for an EvaluatorFactory of kind "team"."""
        if factory.kind != "team":
            raise ValueError(f"eval=warp evaluates predator teams, not kind={factory.kind!r}: use eval=local")
        return cls(factory.spec(), n_epochs=factory.n_epochs, prey=factory.prey, **options)

    def _chunks(self, n_sims: int) -> list[slice]:
        """As few batches as nworld allows, all of one size (each size is a separate allocation on the device)."""
        n_chunks = max(1, -(-n_sims // self.max_sims))
        edges = np.linspace(0, n_sims, n_chunks + 1).astype(int)
        return [slice(lo, hi) for lo, hi in zip(edges[:-1], edges[1:], strict=True)]

    def sim(self, n: int) -> WarpSim:
        """A WarpSim of n worlds, kept for the next chunk of that size (the KEEP_SIMS most recent sizes)."""
        sim = self._sims.pop(n, None)
        if sim is None:
            while len(self._sims) >= KEEP_SIMS:
                self._sims.popitem(last=False)
            sim = WarpSim(self.world.model, n, n_robots=self.world.cfg.n_robots, device=self.device,
                          deterministic=self.deterministic)
        self._sims[n] = sim
        return sim

    def release(self) -> None:
        """Free the device batches (the next chunk allocates again)."""
        self._sims.clear()

    def rollout(self, predators, seeds, epochs, *, trace: bool = False) -> EpochResults:
        """Epoch epochs[b] of evaluation seed seeds[b] for each b, on one WarpSim."""
        sim = self.sim(len(seeds))
        result = run_epochs(self.world, self.task, predators, self.prey, np.asarray(seeds, np.uint64),
                            np.asarray(epochs), trace=trace, labeller=self.labeller, make_sim=lambda n: sim)
        sim.check_overflow()
        return result
