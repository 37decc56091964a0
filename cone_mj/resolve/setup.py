"""`Setup`: what a run's evaluations are, as its config sets them (the method and its Params, the evaluator
factory, the task, the seed), each value checked by its owner.

The runner's `Plan` is a Setup plus where and how long the run goes (experiment/plan.py, from a config it has
typed: `resolved`); the read side rebuilds a run's Setup from its config.yaml of any version (`setup`) to
replay its best team or score the baselines, with the same code, so both build the same evaluator and method.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from cone_mj.resolve.config_schema import migrate
from cone_mj.resolve.method_params import method_params
from cone_mj.resolve.task import make_factory
from cone_mj.tasks.spec import TaskSpec


@dataclass(frozen=True)
class Setup:
    """A run's evaluations as its config sets them: the method and its Params, the evaluator, the task."""

    config: dict  # the whole config as plain data, in today's keys
    method: str  # registry name
    method_params: dict  # n_predators, population_size and the given parameters (method.params win)
    params: Any  # the method's Params, built once from method_params (EvoParams)
    factory: Any  # EvaluatorFactory
    task: TaskSpec  # the resolved task, built once
    seed: int

    def make_method(self):
        """The run's Method, from the Params built when the config was resolved."""
        from cone_mj.evo.registry import get

        return get(self.method).cls(self.params, seed=self.seed)


def resolved(data: dict, factory) -> Setup:
    """The Setup of a config in today's keys (typed: config_schema.typed) and its evaluator factory
    (`make_factory`, already made): the method and its Params; ConfigError (one line) on a bad value."""
    task = factory.spec()
    given, params = method_params(data, task)
    return Setup(
        config=data,
        method=data["method"]["name"],
        method_params=given,
        params=params,
        factory=factory,
        task=task,
        seed=data["seed"],
    )


def setup(config: dict) -> Setup:
    """The Setup of a run's config.yaml of any version (migrated once, here); ConfigError on a bad value."""
    data = migrate(config)
    return resolved(data, make_factory(data))
