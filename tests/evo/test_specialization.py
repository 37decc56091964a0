"""S = A / N, the BST test and the specialization label (SPEC §6, paper Sect. 2.2)."""

import numpy as np
import pytest

from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
from cone_mj.evo.specialization import (
    is_specialized,
    specialization,
    specialization_label,
    summarize,
    switch_summary,
)


def test_one_action_all_lifetime_is_a_perfect_specialist():
    a, n, counts = switch_summary(["pursue"] * 10)
    assert (a, n) == (0, 9) and counts == {"pursue": 10}
    assert specialization(a, n) == 0.0


def test_paper_example_a3_n6_gives_half():
    """Paper Sect. 2.2: A = 3, N = 6 -> S = 0.5 (a non-specialist)."""
    a, n, _ = switch_summary(["pursue", "pursue", "orbit", "orbit", "pursue", "pursue", "orbit"])
    assert (a, n) == (3, 6)
    assert specialization(a, n) == 0.5
    assert not is_specialized(0.5, 0.5) and is_specialized(0.49, 0.5)


def test_epochs_do_not_switch_across_their_boundary():
    """N sums iterations - 1 over epochs; the change between epochs does not count."""
    a, n, counts = switch_summary(
        [["idle", "search"], ["pursue", "pursue", "pursue"]], labels=("idle", "search", "pursue")
    )
    assert (a, n) == (1, 3)
    np.testing.assert_array_equal(counts, [1, 1, 3])
    assert switch_summary([[0, 1, 0], [1, 1]])[:2] == (2, 3)


def test_every_iteration_a_change_gives_one():
    a, n, _ = switch_summary(list("abababab"))
    assert specialization(a, n) == 1.0
    assert specialization(0, 0) == 1.0  # no possible change: no evidence of specialization
    np.testing.assert_allclose(specialization([0, 3, 5], [10, 6, 0]), [0.0, 0.5, 1.0])


def test_unknown_label_is_an_error():
    with pytest.raises(ValueError, match="not among"):
        switch_summary(["fly"], labels=("idle",))


def test_label_is_the_most_frequent_action():
    assert (
        specialization_label([1, 7, 2, 0, 0], ("idle", "search", "pursue", "orbit", "position")) == "search"
    )
    assert specialization_label([3, 3, 0], ("a", "b", "c")) == "a"  # ties: the first label


def test_summarize_matches_the_evaluator_summaries():
    """S and label from an EvalResult agree with the raw counts; counts cover every iteration."""
    ev = SyntheticTeamEvaluator(n_predators=2, n_epochs=3, n_iterations=10)
    teams = np.random.default_rng(0).uniform(-3, 3, (5, 2, 144))
    r = ev.evaluate(teams, np.arange(5, dtype=np.uint64))
    s = summarize(r, bst=0.5)
    np.testing.assert_allclose(s["S"], r.switches / r.possible)
    np.testing.assert_array_equal(s["label"], r.label_counts.argmax(axis=-1))
    np.testing.assert_array_equal(s["specialized"], s["S"] < 0.5)
    np.testing.assert_array_equal(r.label_counts.sum(axis=-1), r.possible + 3)
