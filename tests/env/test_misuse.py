"""Every misuse of the Gymnasium and PettingZoo faces is one line naming the call and what is allowed,
in each library's own terms (gymnasium.error.ResetNeeded, PettingZoo's reset-first AssertionError), and
the environment stays usable afterwards."""

import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
pytest.importorskip("pettingzoo")
from gymnasium.error import ResetNeeded  # noqa: E402

import cone_mj  # noqa: E402
from cone_mj.control import HeuristicPredator  # noqa: E402
from cone_mj.env import as_observation  # noqa: E402
from cone_mj.env.gym import PursuitGymEnv  # noqa: E402
from cone_mj.env.pettingzoo import PursuitParallelEnv  # noqa: E402

OPTS = dict(arena_side=1.0, iterations=5, prey="braitenberg")
GOOD = np.zeros((3, 2))


def one_line(excinfo) -> str:
    text = str(excinfo.value)
    assert text and "\n" not in text, f"not one line: {text!r}"
    return text


def gym_env(**kw):
    return PursuitGymEnv("pursuit", team_type=2, seed=0, **OPTS, **kw)


def pz_env():
    env = PursuitParallelEnv("pursuit", team_type=2, seed=0, **OPTS)
    return env


# -- Gymnasium: step before reset, after the episode ended -----------------------------------------------
def test_gym_step_before_reset_is_reset_needed():
    env = gym_env()
    with pytest.raises(ResetNeeded) as e:
        env.step(GOOD)
    assert one_line(e) == "Cannot call env.step() before calling env.reset()"
    env.reset(seed=0)
    env.step(GOOD)  # usable after reset


@pytest.mark.parametrize(
    "task,kw,side,how",
    [("pursuit", {"team_type": 2}, 1.0, "truncated"), ("validation", {"task_id": 1}, 0.6, "terminated")],
)
def test_gym_step_after_the_episode_ended_is_reset_needed(task, kw, side, how):
    """A heuristic predator catches the prey of validation task 1 (a collision ends it) in a small arena."""
    env = PursuitGymEnv(task, seed=0, **kw, **dict(OPTS, arena_side=side, iterations=200))
    obs, _ = env.reset(seed=0)
    n = env.action_space.shape[0]
    chase = HeuristicPredator()
    chase.reset(np.array([env.env.task.noise_seed], np.uint64))
    for t in range(200):  # pursuit: the 200th step truncates
        obs, _, terminated, truncated, _ = env.step(chase.act(as_observation(obs, n), t)[0])
        if terminated or truncated:
            break
    assert (terminated, truncated) == ((True, False) if how == "terminated" else (False, True))
    with pytest.raises(ResetNeeded) as e:
        env.step(np.ones((n, 2)))
    assert one_line(e) == f"Cannot call env.step() after the episode ended ({how}): call env.reset() first"
    _, info = env.reset()
    assert info["episode_index"] == 1
    env.step(np.ones((n, 2)))


# -- actions: complex, object, text, shape -----------------------------------------------------------------
BAD_ACTIONS = {
    "complex": (
        np.full((3, 2), 0.5 + 0.5j),
        r"action of dtype complex128 is not allowed: expected real numbers "
        r"of shape \(3, 2\).*imaginary part",
    ),
    "complex list": ([[0.5j, 0], [0, 0], [0, 0]], r"action of dtype complex128 is not allowed"),
    "object": (
        np.zeros((3, 2), dtype=object),
        r"action of dtype object is not allowed: expected real numbers",
    ),
    "text": (np.full((3, 2), "1.0"), r"action of dtype <U3 is not allowed: expected real numbers.*text"),
    "shape": (np.zeros((2, 3)), r"action of shape \(2, 3\) is not allowed: expected \(3, 2\)"),
}
if np.dtype(np.longdouble).itemsize > 8:  # x86-64 Linux: 80-bit, does not cast to float64 safely
    BAD_ACTIONS["long double"] = (
        np.zeros((3, 2), np.longdouble),
        f"action of dtype {np.dtype(np.longdouble)} is not allowed",
    )


@pytest.mark.parametrize("case", BAD_ACTIONS)
def test_gym_bad_action_is_one_line_naming_the_call_and_the_env_goes_on(case):
    action, expect = BAD_ACTIONS[case]
    env = gym_env()
    env.reset(seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's ComplexWarning is no answer
        with pytest.raises(ValueError, match=expect) as e:
            env.step(action)
    assert one_line(e).startswith("env.step(action): ")
    obs, *_ = env.step(GOOD)  # the refused step did not happen: this is step 1 of the epoch
    fresh = gym_env()
    fresh.reset(seed=0)
    assert np.array_equal(obs["state"], fresh.step(GOOD)[0]["state"])


@pytest.mark.parametrize("case", ["complex", "object", "text"])
def test_dm_control_face_refuses_the_same_dtypes(case):
    action, expect = BAD_ACTIONS[case]
    env = cone_mj.load("pursuit", team_type=2, seed=0, **OPTS)
    env.reset()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=expect) as e:
            env.step(action)
    assert one_line(e).startswith("env.step(action): ")


def test_ints_bools_and_float32_are_real_numbers():
    """What numpy casts to float64 safely is allowed, as gymnasium's Box.contains allows it."""
    env = gym_env()
    env.reset(seed=0)
    for a in (np.ones((3, 2), int), np.ones((3, 2), bool), np.ones((3, 2), np.float32), [[1, 1]] * 3):
        env.step(a)


# -- PettingZoo: step before reset, after every agent is done, wrong keys, bad actions
# ------------------------
def test_pettingzoo_step_before_reset_is_one_line():
    env = pz_env()
    with pytest.raises(AssertionError) as e:  # PettingZoo's own order check raises AssertionError
        env.step({a: np.zeros(2) for a in env.possible_agents})
    assert isinstance(e.value, ResetNeeded)
    assert one_line(e) == "reset() needs to be called before step."
    with pytest.raises(AssertionError, match="reset\\(\\) needs to be called before state."):
        env.state()


def test_pettingzoo_step_after_every_agent_is_done_is_one_line():
    env = pz_env()
    env.reset(seed=0)
    for _ in range(OPTS["iterations"]):
        env.step({a: np.zeros(2) for a in env.agents})
    assert env.agents == []
    with pytest.raises(AssertionError) as e:
        env.step({a: np.zeros(2) for a in env.possible_agents})
    assert isinstance(e.value, ResetNeeded)
    assert one_line(e) == "step() called after all agents are terminated or truncated: call reset() first"
    env.reset()
    assert env.agents == env.possible_agents


@pytest.mark.parametrize(
    "extra,expect",
    [
        (
            "predator_3",
            "env.step(actions): an action for predator_3 is not allowed: "
            "the live agents are predator_0, predator_1, predator_2",
        ),
        (
            "prey_0",
            "env.step(actions): an action for prey_0 is not allowed: "
            "the live agents are predator_0, predator_1, predator_2",
        ),
    ],
)
def test_pettingzoo_action_for_an_unknown_agent_is_refused(extra, expect):
    env = pz_env()
    obs, _ = env.reset(seed=0)
    actions = {a: np.zeros(2) for a in env.agents}
    with pytest.raises(ValueError) as e:
        env.step({**actions, extra: np.zeros(2)})
    assert one_line(e) == expect
    env.step(actions)  # usable


@pytest.mark.parametrize(
    "case,action,expect",
    [
        (
            "complex",
            np.array([0.5 + 1j, 0.0]),
            r"action of predator_1 of dtype complex128 is not allowed: "
            r"expected real numbers of shape \(2,\)",
        ),
        ("object", np.zeros(2, dtype=object), r"action of predator_1 of dtype object is not allowed"),
        ("text", np.array(["1", "0"]), r"action of predator_1 of dtype <U1 is not allowed"),
        ("shape", np.zeros(3), r"action of predator_1 of shape \(3,\) is not allowed: expected \(2,\)"),
    ],
)
def test_pettingzoo_bad_action_names_the_agent(case, action, expect):
    env = pz_env()
    env.reset(seed=0)
    actions = {a: np.zeros(2) for a in env.agents}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=expect) as e:
            env.step({**actions, "predator_1": action})
    assert one_line(e).startswith("env.step(actions): ")
    env.step(actions)


def test_pettingzoo_actions_must_be_a_dict():
    env = pz_env()
    env.reset(seed=0)
    with pytest.raises(ValueError) as e:
        env.step(np.zeros((3, 2)))
    assert one_line(e) == (
        "env.step(actions): actions of type ndarray are not allowed: "
        "expected a dict from each live agent (predator_0, ...) to its (2,) wheel commands"
    )
