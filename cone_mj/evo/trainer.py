"""Run a method for G generations on an evaluator (Nitschke, Schut & Eiben 2012, Sect. 3.6).

The trainer wires a method (ask/tell) to any evaluator with
`evaluate(teams, seeds) -> EvalResult` (the world's, the synthetic one, or an
EvaluationPool) and collects one record per generation. It never imports MuJoCo.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from cone_mj.core import checks
from cone_mj.evo.method import Method


@dataclasses.dataclass
class TrainResult:
    """The best team over the run and the per-generation history, as `train` returns them.

    Args:
        best_team: the run's best team, (n_predators, controller_genes) (default 144 genes).
        best_fitness: its score (its validation score when the method validates); NaN without one.
        best_generation: the generation it was found in.
        history: one record per generation trained (metrics.csv's row).
        evaluations: the team evaluations over the method's life (resumed runs included).
    """

    best_team: np.ndarray
    best_fitness: float
    best_generation: int
    history: list[dict]
    evaluations: int


def _evaluate(evaluator, request):
    if getattr(evaluator, "accepts_context", False):
        context = f"generation {request.generation} ({request.phase})"
        return evaluator.evaluate(request.teams, request.seeds, context=context)
    return evaluator.evaluate(request.teams, request.seeds)


def train(
    method: Method,
    evaluator,
    generations: int,
    callback: Callable[[dict, Method], None] | None = None,
) -> TrainResult:
    """Run `generations` more generations of `method` on `evaluator`.

    A method restored with `load_state_dict` continues exactly where it stopped.

    Args:
        method: the method to train.
        evaluator (Any): anything with `evaluate(teams, seeds) -> EvalResult` (the world's, the synthetic
            one, or an evaluation pool).
        generations: the generations to run (0 or more).
        callback: `callback(record, method)` after every generation (metrics flushing, checkpoints
            through `method.state_dict()`).

    Returns:
        The run's best team and the records of the generations run.

    Raises:
        ValueError: a bad generations, or an evaluator for another team size than the method's.
    """
    checks.integer("generations", generations, 0)
    n = getattr(evaluator, "n_predators", method.params.n_predators)
    if n != method.params.n_predators:
        raise ValueError(
            f"evaluator has n_predators={n} but the method was built for "
            f"n_predators={method.params.n_predators}"
        )
    history = []
    for _ in range(generations):
        started = time.perf_counter()
        record = method.run_generation(lambda request: _evaluate(evaluator, request))
        record["seconds"] = time.perf_counter() - started
        history.append(record)
        if callback is not None:
            callback(record, method)
    st = method.state
    best = st.run_best_fitness
    return TrainResult(
        best_team=st.run_best_team.copy(),
        best_fitness=float("nan") if best is None else float(best),
        best_generation=st.run_best_generation,
        history=history,
        evaluations=st.total_evaluations,
    )


def run(name: str, evaluator, generations: int, seed: int = 0, **params) -> TrainResult:
    """Build method `name` (cne, ccga, mesp, cone, cone-1..4) for the evaluator's team size and train it.

    Args:
        name: the registry name.
        evaluator (Any): anything with `evaluate(teams, seeds) -> EvalResult` and `n_predators`.
        generations: the generations to run.
        seed: the method's seed.
        **params (Any): the method's Params keywords (n_predators defaults to the evaluator's).

    Returns:
        The run's best team and its history.
    """
    from cone_mj.evo.registry import make_method

    params.setdefault("n_predators", evaluator.n_predators)
    return train(make_method(name, seed=seed, **params), evaluator, generations)
