"""Picklable recipes that build an evaluator inside a worker process (the pool's factories)."""

from __future__ import annotations

import dataclasses
import functools

from cone_mj.tasks.registry import get_task, split_selectors


@dataclasses.dataclass(frozen=True)
class EvaluatorFactory:
    """Builds Evaluator (kind="team") or PreyEvaluator (kind="prey") for a registered task.

    Everything is plain data, so the factory pickles into spawned workers and
    each worker compiles its own world once.
    """

    task: str = "pursuit"
    # the (selector, value) that picks the family's task (team_type, task_id, ...); () = default
    selector: tuple = ()
    overrides: tuple = ()  # sorted (key, value) pairs of task/world options
    n_epochs: int = 10
    prey: str | None = None
    kind: str = "team"
    max_sims: int = 2048

    @classmethod
    def make(
        cls, task: str = "pursuit", *, n_epochs=10, prey=None, kind="team", max_sims=2048, **options
    ) -> EvaluatorFactory:
        """`options`: the family's selector (team_type=2, task_id=3, ...) and the task's world/task
        options."""
        selector, overrides = split_selectors(options)
        factory = cls(
            task,
            tuple(sorted(selector.items())),
            tuple(sorted(overrides.items())),
            n_epochs,
            prey,
            kind,
            max_sims,
        )
        factory.spec()  # validate now, in the parent, with a clear error
        if kind not in ("team", "prey"):
            raise ValueError(f"evaluator kind={kind!r} is not allowed: choose team or prey")
        return factory

    def spec(self):
        """The factory's TaskSpec, built and checked once (workers build it again after unpickling)."""
        return self._spec

    @functools.cached_property
    def _spec(self):
        return get_task(self.task, **dict(self.selector), **dict(self.overrides))

    def __getstate__(self):  # the cached TaskSpec stays behind: workers rebuild it from plain data
        return {k: v for k, v in self.__dict__.items() if k != "_spec"}

    def __call__(self):
        if self.kind == "prey":
            from cone_mj.evaluate.prey_evaluator import PreyEvaluator

            return PreyEvaluator(self.spec(), n_epochs=self.n_epochs, max_sims=self.max_sims)
        from cone_mj.evaluate.evaluator import Evaluator

        return Evaluator(self.spec(), n_epochs=self.n_epochs, prey=self.prey, max_sims=self.max_sims)
