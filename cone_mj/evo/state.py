"""What passes between a method and its evaluator: a batch request, the evolving state, pooled trials."""

from __future__ import annotations

import dataclasses

import numpy as np

from cone_mj.core.seeds import rng_from_json, rng_to_json


@dataclasses.dataclass(frozen=True)
class EvalRequest:
    """One batch of teams to evaluate: (n_teams, n_predators, controller_genes) with a uint64 seed each.

    Args:
        phase: the evaluation phase's name (its context in messages and records).
        generation: the generation it belongs to.
        teams: the (n_teams, n_predators, controller_genes) teams.
        seeds: the (n_teams,) uint64 evaluation seeds.
    """

    phase: str
    generation: int
    teams: np.ndarray
    seeds: np.ndarray


@dataclasses.dataclass
class State:
    """The evolving state common to all methods (exactly resumable through `Method.state_dict`).

    Args:
        generation: the generation being evaluated.
        rng: the method's Generator (method_rng of its seed).
        genomes: CNE (P, G), CCGA (n, P, G), MESP/CONE (n, u, m, L); G = u L (default 6 x 24).
        fitness: each genotype's fitness, genomes.shape[:-1].
        switches: A of the evaluation that gave each genotype its fitness.
        possible: N of that evaluation.
        label: the label index of that evaluation.
        labels: the behaviour labels' names.
        total_evaluations: the team evaluations so far.
        best_team: (n, G) the team of the last evaluated generation.
        best_fitness: its fitness; None before the first.
        run_best_team: (n, G) the best team over the run so far.
        run_best_fitness: its score; None before the first.
        run_best_generation: the generation it was found in (-1 before the first).
        fitness_history: (generations, n_pop) fitness of each population's fittest controller.
        s_history: (generations, n_pop) S of each population's fittest controller.
    """

    generation: int
    rng: np.random.Generator
    genomes: np.ndarray
    fitness: np.ndarray
    switches: np.ndarray
    possible: np.ndarray
    label: np.ndarray
    labels: tuple
    total_evaluations: int
    best_team: np.ndarray
    best_fitness: float | None
    run_best_team: np.ndarray
    run_best_fitness: float | None
    run_best_generation: int
    fitness_history: np.ndarray
    s_history: np.ndarray


@dataclasses.dataclass
class PooledResult:
    """The `trials` evaluations of each genotype as one: fitness averaged, behaviour counts summed."""

    fitness: np.ndarray
    team_fitness: np.ndarray
    switches: np.ndarray
    possible: np.ndarray
    label_counts: np.ndarray
    labels: tuple
    iterations: int


def pool_trials(result, trials: int) -> PooledResult:
    """Fold a batch of `trials` x T teams (trial-major) into T: what each genotype earned over its trials."""

    def fold(x, how):
        x = np.asarray(x)
        return how(x.reshape((trials, len(x) // trials) + x.shape[1:]), axis=0)

    return PooledResult(
        fitness=fold(result.fitness, np.mean),
        team_fitness=fold(result.team_fitness, np.mean),
        switches=fold(result.switches, np.sum),
        possible=fold(result.possible, np.sum),
        label_counts=fold(result.label_counts, np.sum),
        labels=tuple(result.labels),
        iterations=int(result.iterations),
    )


def state_fields(state: State) -> dict:
    """Every field of a method state as numpy arrays and JSON-able values (a Generator as JSON text)."""
    out = {}
    for f in dataclasses.fields(state):
        value = getattr(state, f.name)
        if isinstance(value, np.random.Generator):
            value = rng_to_json(value)
        elif isinstance(value, np.ndarray):
            value = value.copy()
        elif isinstance(value, tuple):
            value = list(value)
        out[f.name] = value
    return out


def restore_fields(state: State, d: dict) -> None:
    """The fields of `state_fields` back into a state, each in the type the state holds."""
    for f in dataclasses.fields(state):
        current, value = getattr(state, f.name), d[f.name]
        if isinstance(current, np.random.Generator):
            value = rng_from_json(str(value))
        elif isinstance(current, np.ndarray):
            value = np.array(value, dtype=current.dtype)
        elif isinstance(current, tuple):
            value = tuple(str(x) for x in value)
        elif value is not None and isinstance(current, int) and not isinstance(current, bool):
            value = int(value)
        setattr(state, f.name, value)
