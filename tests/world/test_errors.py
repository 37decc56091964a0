"""Bad input raises ValueError with one line naming the value and what is allowed."""

import numpy as np
import pytest

import cone_mj


def _one_line(excinfo):
    msg = str(excinfo.value)
    assert "\n" not in msg and len(msg) < 400  # one line; the unknown-option message lists every option
    return msg


@pytest.mark.parametrize(
    "call,expect",
    [
        (lambda: cone_mj.load("chase"), r"unknown task 'chase': choose one of pursuit, validation"),
        (lambda: cone_mj.load("pursuit", team_type=0), r"team_type=0 .*1-10"),
        (lambda: cone_mj.load("pursuit", team_type=11), r"team_type=11 .*1-10"),
        (lambda: cone_mj.load("pursuit", team_type="2"), r"team_type='2' .*1-10"),
        (lambda: cone_mj.load("validation", task_id=4), r"task_id=4 .*1, 2 or 3"),
        (lambda: cone_mj.load("validation", task_id=0), r"task_id=0 .*1, 2 or 3"),
        (lambda: cone_mj.load("pursuit", team_type=2, arena_side=-1.0), r"arena_side=-1.0 .*positive"),
        (lambda: cone_mj.load("pursuit", team_type=2, arena_size=3.0), r"unknown task option 'arena_size'"),
        (lambda: cone_mj.load("pursuit", team_type=2, prey="wolf"), r"prey='wolf' .*braitenberg"),
        (lambda: cone_mj.load("pursuit", team_type=2, seed=-3), r"seed=-3 .*non-negative"),
        (lambda: cone_mj.load("pursuit", team_type=2, iterations=0), r"iterations=0 .*in 1-100000"),
        (
            lambda: cone_mj.load("pursuit", team_type=2, iterations=10**11),
            r"iterations=100000000000 .*in 1-100000",
        ),
        (
            lambda: cone_mj.load("pursuit", team_type=2, arena_side=0.5),
            r"arena_side=0.5 .*4 robots: .*at least 0.66 m",
        ),
        (
            lambda: cone_mj.load("pursuit", team_type=2, approach_weight=2.0),
            r"approach_weight=2.0 .*\[0, 1\]",
        ),
        (
            lambda: cone_mj.load("pursuit", team_type=2, physics="rigid"),
            r"physics='rigid' is not allowed: choose one of wheels, planar",
        ),
        (
            lambda: cone_mj.load("pursuit", team_type=2, physics="planar", push_force=0),
            r"push_force=0 .*positive",
        ),
    ],
)
def test_bad_input_names_value_and_allowed(call, expect):
    with pytest.raises(ValueError, match=expect) as excinfo:
        call()
    _one_line(excinfo)


def test_prey_weights_file_of_wrong_shape(tmp_path):
    bad = tmp_path / "prey.npz"
    np.savez(bad, w_hidden=np.zeros((5, 7)), w_out=np.zeros((2, 5)))
    with pytest.raises(
        ValueError, match=r"its weights read 7 IR sensors, the robot has 8 .*prey=braitenberg"
    ) as e:
        cone_mj.load("pursuit", team_type=2, prey=str(bad))
    _one_line(e)
    np.savez(bad, w_hidden=np.zeros((4, 8)), w_out=np.zeros((2, 5)))
    with pytest.raises(
        ValueError, match=r"w_hidden of shape \(4, 8\) are not allowed: expected \(5, 8\)"
    ) as e:
        cone_mj.load("pursuit", team_type=2, prey=str(bad))
    _one_line(e)
    with pytest.raises(
        ValueError, match=r"is not allowed: choose one of evolved, braitenberg or an \.npz file"
    ):
        cone_mj.load("pursuit", team_type=2, prey=str(tmp_path / "prey.json.npz.txt"))


@pytest.mark.parametrize("team_type", [1, 2, 5, 10])
def test_every_allowed_arena_places_its_robots(team_type):
    """At the smallest allowed side, random start placement succeeds for many epoch seeds."""
    from cone_mj.tasks import get_task
    from cone_mj.world.config import WorldConfig
    from cone_mj.world.world import World

    cfg = get_task("pursuit", team_type=team_type).world
    side = cfg.min_arena_side
    world = World(WorldConfig(n_predators=cfg.n_predators, n_prey=cfg.n_prey, arena_side=side))
    for seed in range(300):
        starts = world.sample_starts(np.random.default_rng(seed))
        gaps = np.hypot(*(starts[:, None, :2] - starts[None, :, :2]).T)[np.triu_indices(len(starts), 1)]
        assert gaps.min() >= 2 * 0.0275 + cfg.start_spacing
    with pytest.raises(ValueError, match="arena_side"):
        WorldConfig(n_predators=cfg.n_predators, n_prey=cfg.n_prey, arena_side=side - 0.01)
