"""EvaluationPool on MuJoCo Warp (eval=warp): one evaluator in this process, nworld worlds per device batch.

`WarpEvaluationPool(factory, device=..., nworld=...)` has the interface of
`cone_mj.evaluate.pools.local.EvaluationPool` (`evaluate(teams, seeds,
context=)`, `n_predators`, `n_epochs`, `last_stats`, `close()`). There are no
workers: the device runs the worlds in parallel and (loop="device", the
default) the controllers and the scoring too. Warp is imported when the pool is built, never
by eval=local or eval=ray.
"""

from __future__ import annotations

import time

import numpy as np

from cone_mj.evaluate.pools.shared import Closing, batch_stats
from cone_mj.evaluate.result import EvalResult


class WarpEvaluationPool(Closing):
    """Evaluator on a Warp device: `evaluate(teams, seeds, context=...) -> EvalResult`."""

    accepts_context = True

    def __init__(
        self,
        factory,
        *,
        device: str = "cpu",
        nworld: int | None = None,
        deterministic: bool = True,
        loop: str = "device",
    ):
        from cone_mj.evaluate.warp_device import resolve_device
        from cone_mj.evaluate.warp_evaluator import WarpEvaluator

        self.device = resolve_device(device)
        self._evaluator = WarpEvaluator.from_factory(
            factory, device=self.device, nworld=nworld, deterministic=deterministic, loop=loop
        )
        self.n_predators, self.n_epochs = int(self._evaluator.n_predators), int(self._evaluator.n_epochs)
        self.nworld = self._evaluator.max_sims
        self.last_stats: dict = {}
        self._closed = False

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray, context: str | None = None) -> EvalResult:
        """Evaluate a batch; a failure names `context` (e.g. "generation 3 (genotypes)")."""
        if self._closed:
            raise RuntimeError("the Warp evaluation pool is closed")
        started = time.perf_counter()
        try:
            result = self._evaluator.evaluate(np.asarray(teams), np.asarray(seeds, dtype=np.uint64))
        except RuntimeError as e:
            raise RuntimeError(
                f"eval=warp on {self.device} failed while evaluating {context or 'the batch'}: {e}"
            ) from e
        self.last_stats = batch_stats(len(teams), time.perf_counter() - started)
        return result

    def close(self) -> None:
        """Release the device batches (idempotent)."""
        if not self._closed:
            self._closed = True
            self._evaluator.release()
