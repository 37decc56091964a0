"""physics= reaches the world from every entry point: cone_mj.load, task options and the protocol key."""

import pytest

import cone_mj
from cone_mj.experiment.cli import UsageError, validate


def test_load_builds_the_planar_world():
    env = cone_mj.load("pursuit", team_type=2, physics="planar", arena_side=1.0)
    assert env.task.world.cfg.physics == "planar"
    assert env.physics.model.nq == 4 * 3  # x, y, yaw per robot


@pytest.mark.parametrize(
    "overrides,physics",
    [
        ([], "planar"),  # quick
        (["protocol=lab"], "planar"),
        (["protocol=smoke"], "wheels"),
        (["protocol=paper"], "wheels"),
        (["protocol=smoke", "+task.options.physics=planar"], "planar"),
        (["protocol=lab", "protocol.physics=wheels"], "wheels"),
        (["protocol.physics=planar", "+task.options.physics=wheels"], "wheels"),  # the task option wins
    ],
)
def test_cli_physics_option_and_protocol_key(overrides, physics):
    assert validate(overrides)[1].factory.spec().world.physics == physics


@pytest.mark.parametrize(
    "overrides,expect",
    [
        (["protocol.physics=rigid"], "protocol.physics='rigid' is not allowed: choose one of wheels, planar"),
        (
            ["+task.options.physics=rigid"],
            "task.options.physics='rigid' is not allowed: choose one of wheels, planar",
        ),
    ],
)
def test_bad_physics_is_one_line(overrides, expect):
    with pytest.raises(UsageError) as e:
        validate(overrides)
    assert str(e.value) == expect
