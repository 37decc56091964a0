"""Fitness of the tasks (SPEC §3) on hand-made capture sequences."""

import numpy as np
import pytest

from cone_mj.tasks import ALL_TASKS, TEAM_TYPES, Scorer, get_task
from cone_mj.tasks.fitness import approach_term


def test_team_types_match_table_1():
    assert [TEAM_TYPES[t] for t in range(1, 11)] == [
        (2, 1),
        (3, 1),
        (4, 1),
        (5, 1),
        (6, 1),
        (2, 2),
        (3, 2),
        (4, 2),
        (5, 2),
        (6, 2),
    ]
    assert len(ALL_TASKS) == 13


def test_pursuit_counts_captured_prey_iterations_summed_over_prey():
    task = get_task("pursuit", team_type=6, iterations=4)
    sc = Scorer(task, 1)
    moving = np.ones((1, 4))
    for t, caught in enumerate(([1, 0], [1, 1], [0, 0], [0, 1])):
        assert not sc.done.any()
        sc.update(t, np.array([caught], bool), moving)
    assert sc.capture[0] == 4 and sc.done.all()
    assert np.array_equal(sc.per_predator, [[4, 4]])


@pytest.mark.parametrize("task_id", [1, 2])
def test_validation_fitness_is_iterations_left_after_capture(task_id):
    task = get_task("validation", task_id=task_id, iterations=10)
    sc = Scorer(task, 2)
    moving = np.ones((2, 3))
    for t in range(10):
        caught = np.array([[t == 3], [False]])
        sc.update(t, caught, moving)
        if t == 3:
            assert sc.done[0] and not sc.done[1]
    assert np.array_equal(sc.capture, [10 - 3 - 1, 0])
    assert np.array_equal(sc.capture_time, [3, -1])


def test_validation_3_counts_iterations_immobilized():
    task = get_task("validation", task_id=3, iterations=5)
    assert task.rule == "immobilized" and task.k == 3 and not task.end_on_capture
    sc = Scorer(task, 1)
    for t, c in enumerate([0, 1, 1, 0, 1]):
        sc.update(t, np.array([[c]], bool), np.ones((1, 4)))
    assert sc.capture[0] == 3


def test_idle_exclusion_charges_each_stationary_predator():
    task = get_task("pursuit", team_type=1, iterations=3, idle_exclusion=True)
    sc = Scorer(task, 1)
    still, moving = 0.0, 1.0
    r = sc.update(0, np.array([[True]]), np.array([[still, moving, moving]]))
    assert np.array_equal(r, [[0.0, 1.0]])
    sc.update(1, np.array([[True]]), np.array([[still, still, moving]]))
    sc.update(2, np.array([[False]]), np.array([[moving, moving, moving]]))
    assert np.array_equal(sc.per_predator, [[2 - 2, 2 - 1]])
    plain = get_task("pursuit", team_type=1, iterations=3)
    assert not plain.idle_exclusion and plain.min_reward == 0.0


def test_approach_term_adds_weighted_kth_closeness_and_keeps_capture_apart():
    """Team type 1 (k = 2 of 2 predators): the term is the farther predator's closeness."""
    task = get_task("pursuit", team_type=1, iterations=2, approach_weight=0.1)
    sc = Scorer(task, 1)
    moving = np.ones((1, 3))
    r = sc.update(0, np.array([[True]]), moving, np.array([[1.0, 0.0]]))
    assert np.allclose(r, [[1.0, 1.0]])  # one predator at the prey is not a capture by two
    sc.update(1, np.array([[False]]), moving, np.array([[0.5, 0.7]]))
    assert sc.capture[0] == 1.0  # the capture score alone
    assert np.allclose(sc.per_predator, [[1.0 + 0.0 + 0.05] * 2])
    assert task.max_reward == pytest.approx(1.1)
    with pytest.raises(ValueError, match="proximity"):
        Scorer(task, 1).update(0, np.array([[True]]), moving)
    paper = get_task("pursuit", team_type=1, iterations=2)
    sc = Scorer(paper, 1)
    sc.update(0, np.array([[True]]), moving, np.array([[1.0, 1.0]]))
    assert np.array_equal(sc.per_predator, [[1.0, 1.0]])  # weight 0: the paper's fitness


def test_approach_term_ignores_predators_beyond_the_k_closest():
    """Team type 2 (k = 2 of 3): the third predator moving away leaves the term alone; a captor does not."""
    task = get_task("pursuit", team_type=2, iterations=5, approach_weight=0.1)
    sc = Scorer(task, 1)
    moving, free = np.ones((1, 4)), np.array([[False]])
    gains = [
        sc.update(t, free, moving, np.array([[0.9, 0.6, x]]))[0, 0] for t, x in enumerate((0.5, 0.2, 0.0))
    ]
    assert np.allclose(gains, 0.06)
    assert sc.update(3, free, moving, np.array([[0.9, 0.3, 0.0]]))[0, 0] == pytest.approx(0.03)


def test_approach_term_per_prey_is_averaged_over_prey():
    """(B, n_pred, n_prey) closeness: the k-th largest of each prey's column, mean over prey; k capped at
    n_pred."""
    prox = np.array([[[0.9, 0.1], [0.6, 0.8], [0.2, 0.4]]])  # 3 predators x 2 prey
    assert approach_term(prox, 2) == pytest.approx([(0.6 + 0.4) / 2])
    assert approach_term(prox, 1) == pytest.approx([(0.9 + 0.8) / 2])
    assert approach_term(prox[..., 0], 5) == pytest.approx([0.2])


def test_evaluator_capture_fitness_ignores_the_approach_term():
    """Same teams and seeds with and without the approach term: same capture fitness, larger fitness."""
    from cone_mj.evaluate.evaluator import Evaluator

    teams = np.random.default_rng(0).uniform(-1, 1, (6, 2, 144))
    seeds = np.arange(6, dtype=np.uint64)
    results = [
        Evaluator(
            get_task("pursuit", team_type=1, arena_side=0.7, iterations=60, approach_weight=w),
            n_epochs=1,
            prey="braitenberg",
        ).evaluate(teams, seeds)
        for w in (0.0, 0.1)
    ]
    plain, shaped = results
    assert np.array_equal(plain.capture_fitness, shaped.capture_fitness)
    assert np.array_equal(plain.capture_fitness, plain.team_fitness)
    assert np.all(shaped.team_fitness >= plain.team_fitness) and np.any(
        shaped.team_fitness > plain.team_fitness
    )


def test_closest_k_rule_pays_each_of_the_k_closest_and_no_other():
    """approach_rule=closest_k (k = 2 of 3): the mean of the two closest; one predator coming closer pays even
    when its partner is far (the credit a coevolved predator needs), the third predator is still free."""
    prox = np.array([[0.9, 0.1, 0.0]])
    assert approach_term(prox, 2, "closest_k") == pytest.approx([0.5])
    assert approach_term(np.array([[0.9, 0.1, 0.05]]), 2, "closest_k") == pytest.approx([0.5])  # third free
    assert approach_term(np.array([[1.0, 0.1, 0.0]]), 2, "closest_k") > approach_term(prox, 2, "closest_k")
    assert approach_term(np.array([[1.0, 0.1, 0.0]]), 2) == approach_term(prox, 2)  # kth: no credit for it
    per_prey = np.array([[[0.9, 0.1], [0.6, 0.8], [0.2, 0.4]]])
    assert approach_term(per_prey, 2, "closest_k") == pytest.approx([((0.9 + 0.6) / 2 + (0.8 + 0.4) / 2) / 2])
    task = get_task("pursuit", team_type=2, iterations=5, approach_weight=0.1, approach_rule="closest_k")
    sc = Scorer(task, 1)
    gain = sc.update(0, np.array([[False]]), np.ones((1, 4)), prox)[0, 0]
    assert gain == pytest.approx(0.05)
    with pytest.raises(
        ValueError, match=r"approach_rule='mean' is not allowed: choose one of kth, closest_k"
    ):
        get_task("pursuit", team_type=2, approach_rule="mean")
