"""EvalResult: shapes are checked, concatenate joins along the team axis, select takes teams."""

import numpy as np
import pytest

from cone_mj.evaluate.result import EvalResult, concatenate
from tests.evo.helpers import ScriptedEvaluator


def _result(n_teams, offset=0.0):
    teams = np.full((n_teams, 2, 144), offset) + np.arange(n_teams)[:, None, None]
    return ScriptedEvaluator(2, switches=[1, 2]).evaluate(teams, None)


def test_concatenate_joins_teams_and_adds_iterations():
    a, b = _result(3), _result(2, offset=10.0)
    joined = concatenate([a, b])
    assert joined.n_teams == 5 and joined.n_predators == 2
    np.testing.assert_array_equal(joined.fitness, np.r_[a.fitness, b.fitness])
    np.testing.assert_array_equal(joined.label_counts, np.r_[a.label_counts, b.label_counts])
    assert joined.iterations == a.iterations + b.iterations
    assert EvalResult.concatenate([a, b]).team_fitness.tolist() == joined.team_fitness.tolist()
    np.testing.assert_array_equal(joined.select(slice(3, 5)).fitness, b.fitness)
    np.testing.assert_array_equal(joined.select([4]).switches, b.switches[1:])


def test_concatenate_rejects_mixed_labels_and_nothing():
    a = _result(1)
    other = EvalResult(**{**a.__dict__, "label_counts": a.label_counts[..., :2], "labels": ("x", "y")})
    with pytest.raises(ValueError, match="labels"):
        concatenate([a, other])
    with pytest.raises(ValueError, match="at least one"):
        concatenate([])


def test_shapes_are_checked():
    a = _result(2)
    with pytest.raises(ValueError, match=r"team_fitness has shape \(3,\), expected \(2,\)"):
        EvalResult(**{**a.__dict__, "team_fitness": np.zeros(3)})
    with pytest.raises(ValueError, match="label_counts"):
        EvalResult(**{**a.__dict__, "label_counts": np.zeros((2, 2, 4))})
