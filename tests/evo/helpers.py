"""Hand-built evaluators for the evo tests: known fitness, known behaviour summaries."""

from __future__ import annotations

import numpy as np

from cone_mj.evaluate.result import EvalResult


class ScriptedEvaluator:
    """Fitness from `fitness_fn(teams, seeds, call) -> (T, n)` (default: sum of each predator's genes);
    predator p shows A = switches[p] (or switches(call)[p]) of N = possible and the label index labels[p]."""

    def __init__(self, n_predators, fitness_fn=None, switches=None, possible=100, labels=None, n_labels=5):
        self.n_predators, self.n_epochs = n_predators, 1
        self.fitness_fn = fitness_fn
        self.switches = np.zeros(n_predators, int) if switches is None else switches
        self.possible = possible
        self.label_idx = np.zeros(n_predators, int) if labels is None else np.asarray(labels)
        self.n_labels = n_labels
        self.calls: list[int] = []  # teams per evaluate() call

    def evaluate(self, teams, seeds):
        teams = np.asarray(teams)
        n_teams = len(teams)
        call = len(self.calls)
        self.calls.append(n_teams)
        if self.fitness_fn is None:
            fitness = teams.sum(axis=2)
        else:
            fitness = np.asarray(self.fitness_fn(teams, seeds, call), dtype=float)
        switches = np.asarray(self.switches(call) if callable(self.switches) else self.switches)
        counts = np.zeros((n_teams, self.n_predators, self.n_labels), int)
        counts[:, np.arange(self.n_predators), self.label_idx] = self.possible + 1
        return EvalResult(
            fitness=fitness,
            team_fitness=fitness.mean(axis=1),
            epoch_fitness=fitness.mean(axis=1)[:, None],
            switches=np.broadcast_to(switches, (n_teams, self.n_predators)).copy(),
            possible=np.full((n_teams, self.n_predators), self.possible),
            label_counts=counts,
            iterations=n_teams * (self.possible + 1),
        )


def run_generation(method, evaluator):
    """One generation through ask/tell; returns (record, phases asked)."""
    phases = []
    while (req := method.ask_batch()) is not None:
        phases.append(req.phase)
        method.tell_batch(evaluator.evaluate(req.teams, req.seeds))
    return method.advance(), phases


class EnvProbe:
    """Evaluator whose fitness reports the worker's BLAS thread variables (pool tests)."""

    n_predators, n_epochs = 1, 1
    names = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

    def evaluate(self, teams, seeds):
        import os

        value = float(all(os.environ.get(k) == "1" for k in self.names))
        return ScriptedEvaluator(1, lambda t, s, c: np.full((len(t), 1), value)).evaluate(teams, seeds)


class BrokenFactory:
    """A factory whose evaluator cannot be built."""

    def __call__(self):
        raise OSError("no such model file")
