"""The batched controllers: shapes, ranges, and the heuristic predator's pursuit."""

import numpy as np
import pytest

from cone_mj.control import BraitenbergPrey, HeuristicPredator, PredatorNet, PreyNet, load_prey_weights
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task


def test_heuristic_predator_finds_and_touches_a_prey():
    """In a 1 m arena the heuristic predator touches the prey within 600 iterations (60 s), every seed."""
    task = get_task("validation", task_id=1, arena_side=1.0, iterations=600)
    ev = Evaluator(task, n_epochs=1, prey="braitenberg")
    res = ev.rollout(HeuristicPredator(), np.arange(6), np.zeros(6, int))
    assert (res.capture_time >= 0).all(), res.capture_time


def test_predator_net_hidden_state_is_recurrent_and_reset():
    from cone_mj.world.world import Observation

    g = np.random.default_rng(0).uniform(-5, 5, (2, 3, 144))
    net = PredatorNet(g)
    obs = Observation(
        ir=np.random.rand(2, 4, 8),
        light=np.random.rand(2, 3, 8),
        pose=np.zeros((2, 4, 3)),
        velocity=np.zeros((2, 4, 3)),
        n_predators=3,
    )
    a, b = net.act(obs, 0), net.act(obs, 1)
    assert a.shape == (2, 3, 2) and np.all(np.abs(a) <= 1)
    assert not np.allclose(a, b)  # previous hidden activations feed back
    net.reset()
    assert np.allclose(net.act(obs, 0), a)


def test_prey_net_and_braitenberg_commands_in_range():
    from cone_mj.world.world import Observation

    obs = Observation(
        ir=np.random.rand(5, 3, 8),
        light=np.zeros((5, 1, 8)),
        pose=np.zeros((5, 3, 3)),
        velocity=np.zeros((5, 3, 3)),
        n_predators=1,
    )
    net = PreyNet(np.ones((5, 8)), np.ones((2, 5)))
    assert net.act(obs, 0).shape == (5, 2, 2)
    brait = BraitenbergPrey()
    brait.reset(np.arange(5, dtype=np.uint64))
    cmd = brait.act(obs, 0)
    assert cmd.shape == (5, 2, 2) and np.all(np.abs(cmd) <= 1)


def test_prey_weights_of_the_wrong_shape_are_refused(tmp_path):
    bad = tmp_path / "prey.npz"
    np.savez(bad, w_hidden=np.zeros((4, 8)), w_out=np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"w_hidden of shape \(4, 8\).*expected \(5, 8\)"):
        load_prey_weights(bad)
    good = tmp_path / "good.npz"
    np.savez(good, w_hidden=np.zeros((5, 8)), w_out=np.zeros((2, 5)))
    assert isinstance(load_prey_weights(good), PreyNet)


def test_the_shipped_evolved_prey_is_the_default():
    import cone_mj
    from cone_mj.control.prey import default_prey, evolved_prey_path

    assert evolved_prey_path().is_file()
    assert default_prey() == "evolved"
    env = cone_mj.load("pursuit", team_type=1, seed=0, iterations=5)
    assert isinstance(env.task.prey, PreyNet)
    shipped = load_prey_weights(evolved_prey_path())
    assert np.array_equal(env.task.prey.w_hidden, shipped.w_hidden)
