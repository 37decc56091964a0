"""`PublicAskTell`: a Method's face of the public ask/tell protocol (cone_mj/evo/strategy.py), on its batches.

The runner asks and tells batches with their seeds and behaviour counts (`ask_batch`/`tell_batch`); a loop
outside it asks teams and tells fitness, and a generation whose batches are all told is bred at once.
"""

from __future__ import annotations

import numpy as np

from cone_mj.evo.strategy import fitness_result


class PublicAskTell:
    """ask() teams, tell(fitness), best_team: what every Method offers a loop of its user's."""

    _next = _open = None  # the generation's next batch, built once the last was told; the batch asked
    last_record: dict | None = None  # tell()'s record of the last generation it bred

    def ask(self) -> np.ndarray:
        """The next batch of teams (n, n_predators, controller_genes), for a loop outside the runner."""
        if self._open is not None:
            raise RuntimeError("tell() the fitness of the previous ask() before asking again")
        request, self._next = self._next, None
        self._open = self.ask_batch() if request is None else request
        return self._open.teams

    def tell(self, fitness) -> None:
        """The fitness of the last ask()'s teams: team fitness (n,), per-predator (n, n_predators), or the
        evaluator's EvalResult (its behaviour counts give S and the labels). A generation whose batches are
        all told is then bred at once (the fittest evaluated team its candidate, no validation)."""
        if self._open is None:
            raise RuntimeError("tell() without a pending ask()")
        if not hasattr(fitness, "team_fitness"):
            fitness = fitness_result(fitness, len(self._open.teams), self.params.n_predators)
        self.tell_batch(fitness)
        self._open, self._next = None, self.ask_batch()
        if self._next is None:  # the generation is evaluated: state_dict() is available again
            self.last_record = self.advance()

    @property
    def best_team(self) -> np.ndarray:
        """The fittest team over the run so far (by its validation score when the runner validates)."""
        return self.state.run_best_team
