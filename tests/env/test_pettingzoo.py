"""The PettingZoo parallel face passes PettingZoo's own parallel_api_test, with Box or Dict observations."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
from pettingzoo.test import parallel_api_test  # noqa: E402

from cone_mj.env.pettingzoo import PursuitParallelEnv  # noqa: E402

OPTS = dict(arena_side=1.0, iterations=40, prey="braitenberg")


@pytest.mark.parametrize("observation", ["box", "dict"])
@pytest.mark.parametrize("task,kw", [("pursuit", {"team_type": 7}), ("validation", {"task_id": 2})])
def test_parallel_api_test_passes(task, kw, observation):
    parallel_api_test(PursuitParallelEnv(task, seed=0, observation=observation, **kw, **OPTS), num_cycles=100)


def test_agents_are_the_predators_and_share_the_team_reward():
    env = PursuitParallelEnv("pursuit", team_type=2, seed=0, **OPTS)
    obs, _ = env.reset(seed=3)
    assert env.agents == ["predator_0", "predator_1", "predator_2"] and env.render_mode is None
    assert obs["predator_1"].shape == (16,) and env.state().shape == (4, 6)
    _, rewards, _, _, _ = env.step({a: np.ones(2) for a in env.agents})
    assert len(set(rewards.values())) == 1
    with pytest.raises(ValueError, match="actions for predator_2 are missing"):
        env.step({"predator_0": np.ones(2), "predator_1": np.ones(2)})
    with pytest.raises(
        ValueError, match=r"action of predator_1 of shape \(3,\) is not allowed: expected \(2,\)"
    ):
        env.step({"predator_0": np.ones(2), "predator_1": np.ones(3), "predator_2": np.ones(2)})


def test_the_box_is_the_dict_view_in_layout_order():
    """observation='dict' keeps the structured {ir, light} view; the Box default is the same numbers in a
    row."""
    flat = PursuitParallelEnv("pursuit", team_type=2, seed=0, **OPTS)
    structured = PursuitParallelEnv("pursuit", team_type=2, seed=0, observation="dict", **OPTS)
    assert flat.layout == {"ir": slice(0, 8), "light": slice(8, 16)}
    assert flat.observation_space("predator_0").shape == (16,)
    assert set(structured.observation_space("predator_0").spaces) == {"ir", "light"}
    pairs = [(flat.reset(seed=2)[0], structured.reset(seed=2)[0])]
    act = {a: np.array([0.8, 0.3]) for a in flat.agents}
    for _ in range(5):
        pairs.append((flat.step(act)[0], structured.step(act)[0]))
    for box, dct in pairs:
        for a in flat.possible_agents:
            for key, where in flat.layout.items():
                assert np.array_equal(box[a][where], dct[a][key])
    assert any(box["predator_0"].any() for box, _ in pairs)  # something was sensed


@pytest.mark.parametrize(
    "kw,expect",
    [
        (
            {"observation": "flat"},
            "observation='flat' is not allowed: use 'box' (one array per agent, IR then light) or 'dict'",
        ),
        ({"render_mode": "human"}, "render_mode='human' is not allowed: the PettingZoo face does not render"),
    ],
)
def test_bad_options_are_one_line(kw, expect):
    with pytest.raises(ValueError) as e:
        PursuitParallelEnv("pursuit", team_type=2, **kw)
    assert str(e.value).startswith(expect) and "\n" not in str(e.value)
