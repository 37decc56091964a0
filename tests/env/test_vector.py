"""The vector env: environment i with seed s is, to the bit, a PursuitGymEnv reset with seed s, across
gymnasium's NEXT_STEP autoresets, on both physics; its misuse is one line."""

import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.error import ResetNeeded  # noqa: E402
from gymnasium.vector import AutoresetMode, SyncVectorEnv  # noqa: E402

import cone_mj  # noqa: E402
from cone_mj.env.gym import PursuitGymEnv  # noqa: E402
from cone_mj.world.config import PHYSICS  # noqa: E402

N, STEPS, SEED = 4, 100, 7
# validation task 1 in a small arena: collisions end episodes at different steps (streams out of step), with
# the approach term; pursuit with the idle penalty and short epochs: truncations every 30 steps
CASES = {
    "validation-1": ("validation", dict(task_id=1, arena_side=0.6, iterations=40, approach_weight=0.3)),
    "pursuit-2": ("pursuit", dict(team_type=2, arena_side=1.0, iterations=30, idle_exclusion=True)),
}


def _actions(n_predators, steps=STEPS):
    """Wheel commands (steps, N, n, 2), partly out of [-1, 1] (clipped alike by both)."""
    return np.random.default_rng(5).uniform(-1.2, 1.2, (steps, N, n_predators, 2))


def _run(envs, actions):
    out = [envs.reset(seed=SEED)[0]]
    for a in actions:
        obs, rew, term, trunc, _ = envs.step(a)
        out.append((obs, rew, term, trunc))
    return out


@pytest.mark.parametrize("physics", PHYSICS)
@pytest.mark.parametrize("case", CASES)
def test_environment_i_is_the_gym_env_with_seed_s_plus_i(case, physics):
    task, kw = CASES[case]
    # the default; see test_braitenberg_prey_is_batch_dependent
    kw = dict(kw, physics=physics, prey="evolved")
    vec = cone_mj.make_vec(task, N, **kw)
    ref = SyncVectorEnv([lambda: PursuitGymEnv(task, **kw) for _ in range(N)])  # env i: reset(seed=SEED + i)
    assert vec.metadata["autoreset_mode"] == ref.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    actions = _actions(vec.single_action_space.shape[0])
    got, want = _run(vec, actions), _run(ref, actions)
    for key in want[0]:
        assert np.array_equal(got[0][key], want[0][key]), f"reset {key}"
    ends = 0
    for t, ((o, r, te, tr), (o2, r2, te2, tr2)) in enumerate(zip(got[1:], want[1:], strict=True)):
        for key in o2:
            assert o[key].dtype == o2[key].dtype and np.array_equal(o[key], o2[key]), f"step {t} {key}"
        assert np.array_equal(r, r2) and np.array_equal(te, te2) and np.array_equal(tr, tr2), f"step {t}"
        ends += int(te.sum() + tr.sum())
    assert ends >= N  # episodes did end and restart within the run
    if task == "validation":
        assert any(s[2].any() for s in got[1:]), "no capture ended an episode: the test lost its point"


def test_braitenberg_prey_is_batch_dependent():
    """The Braitenberg prey's IR sums (`ir @ weights`) round by the IR array's memory layout, which a batch of
    more than one changes (simulations innermost): one environment is bit-identical, four agree to ~1e-16
    after a step and then drift apart, as the evaluator's batches do with that prey."""
    kw = dict(task_id=1, arena_side=0.6, iterations=40, prey="braitenberg")
    for n in (1, N):
        vec = cone_mj.make_vec("validation", n, **kw)
        ref = SyncVectorEnv([lambda: PursuitGymEnv("validation", **kw) for _ in range(n)])
        actions = _actions(1, 60 if n == 1 else 1)[:, :n]
        got, want = _run(vec, actions), _run(ref, actions)
        diff = max(
            np.abs(g[0]["state"] - w[0]["state"]).max() for g, w in zip(got[1:], want[1:], strict=True)
        )
        assert diff == 0.0 if n == 1 else diff < 1e-12


def test_streams_out_of_step_and_a_reset_mask():
    """reset(seed=[...]) with None keeps a stream going; reset_mask resets only some environments."""
    kw = dict(team_type=2, arena_side=1.0, iterations=30, prey="braitenberg")
    vec = cone_mj.make_vec("pursuit", 3, seed=0, **kw)
    _, info = vec.reset()
    assert info["episode_index"].tolist() == [0, 0, 0]
    _, info = vec.reset(seed=[None, 5, None])
    assert info["episode_index"].tolist() == [1, 0, 1]
    obs, info = vec.reset(options={"reset_mask": np.array([False, True, False])})
    assert info["episode_index"].tolist() == [1, 1, 1] and info["_episode_index"].tolist() == [
        False,
        True,
        False,
    ]
    single = PursuitGymEnv("pursuit", **kw)
    single.reset(seed=5)
    assert np.array_equal(obs["state"][1], single.reset()[0]["state"])


def test_gymnasium_make_vec_uses_the_vector_entry_point():
    import cone_mj.env.gym  # noqa: F401  registers the ids

    envs = gymnasium.make_vec("cone_mj/Pursuit-v0", num_envs=2, team_type=2, iterations=5, prey="braitenberg")
    assert type(envs).__name__ == "PursuitVectorEnv" and envs.num_envs == 2
    obs, _ = envs.reset(seed=0)
    assert obs["ir"].shape == (2, 3, 8) and envs.action_space.shape == (2, 3, 2)
    env = gymnasium.make("cone_mj/Validation-v0", task_id=1, iterations=5, prey="braitenberg")
    assert env.action_space.shape == (1, 2)


# -- misuse ---------------------------------------------------------------------------------------------
def _vec():
    return cone_mj.make_vec(
        "pursuit", N, team_type=2, seed=0, arena_side=1.0, iterations=5, prey="braitenberg"
    )


def test_step_before_reset_is_reset_needed():
    vec = _vec()
    with pytest.raises(ResetNeeded) as e:
        vec.step(np.zeros((N, 3, 2)))
    assert str(e.value) == "Cannot call envs.step() before calling envs.reset()"


@pytest.mark.parametrize(
    "actions,expect",
    [
        (
            np.zeros((3, 2)),
            "envs.step(actions): actions of shape (3, 2) are not allowed: expected (4, 3, 2), "
            "one (3, 2) wheel command array per environment",
        ),
        (
            np.zeros((5, 3, 2)),
            "envs.step(actions): actions of shape (5, 3, 2) are not allowed: expected (4, 3, 2), "
            "one (3, 2) wheel command array per environment",
        ),
        (
            np.zeros((N, 3, 2), complex),
            "envs.step(actions): actions of dtype complex128 are not allowed: expected "
            "real numbers of shape (4, 3, 2) (bool, integer or float up to 64 bits; "
            "a complex value would lose its imaginary part)",
        ),
        (
            np.zeros((N, 3, 2), object),
            "envs.step(actions): actions of dtype object are not allowed: expected "
            "real numbers of shape (4, 3, 2) (bool, integer or float up to 64 bits; "
            "an object array is not cast element by element)",
        ),
        (
            np.full((N, 3, 2), np.inf),
            "envs.step(actions): actions hold 24 non-finite values (NaN or inf), the first "
            "at index (0, 0, 0): every wheel command must be finite",
        ),
    ],
)
def test_bad_actions_are_one_line_and_change_nothing(actions, expect):
    vec, ref = _vec(), _vec()
    vec.reset(seed=0), ref.reset(seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError) as e:
            vec.step(actions)
    assert str(e.value) == expect
    good = np.full((N, 3, 2), 0.5)
    assert np.array_equal(vec.step(good)[0]["state"], ref.step(good)[0]["state"])


@pytest.mark.parametrize(
    "seed,expect",
    [
        (
            1.5,
            "reset(seed=1.5) is not allowed: expected an integer or 4 seeds (int or None), one per "
            "environment",
        ),
        (
            [1, 2],
            "reset(seed=[2 seeds]) is not allowed: expected an integer or 4 seeds (int or None), one per "
            "environment",
        ),
        ([0, 1, 2, -3], "seed=-3 is not allowed: it must be a non-negative integer below 2**64"),
    ],
)
def test_bad_seeds_are_one_line(seed, expect):
    vec = _vec()
    with pytest.raises(ValueError) as e:
        vec.reset(seed=seed)
    assert str(e.value) == expect
    obs, _ = vec.reset(seed=np.int64(3))  # numpy integers are integers
    assert np.array_equal(obs["state"][0], _vec().reset(seed=3)[0]["state"][0])


def test_other_autoreset_modes_and_render_are_refused():
    with pytest.raises(
        ValueError, match="autoreset_mode=<AutoresetMode.SAME_STEP: 'SameStep'> is not allowed"
    ):
        cone_mj.make_vec("pursuit", 2, autoreset_mode=AutoresetMode.SAME_STEP)
    with pytest.raises(ValueError, match="render_mode='rgb_array' is not allowed"):
        cone_mj.make_vec("pursuit", 2, render_mode="rgb_array")


def test_braitenberg_noise_of_streams_out_of_step_is_their_own():
    """BraitenbergPrey given one iteration per simulation draws what each would draw at its own iteration."""
    from cone_mj.control.braitenberg import BraitenbergPrey

    seeds = np.arange(5, dtype=np.uint64) * 977 + 3
    shared, per = BraitenbergPrey(), BraitenbergPrey()
    shared.reset(seeds), per.reset(seeds)
    ts = np.array([0, 7, 19, 20, 33])
    u, sign = per._noise(ts, 2)
    for i, t in enumerate(ts):
        u1, sign1 = shared._noise(int(t), 2)
        assert np.array_equal(u[i], u1[i]) and np.array_equal(sign[i], sign1[i])


def test_reset_and_step_after_close_are_one_line():
    """gymnasium's convention (AsyncVectorEnv's): any call after close() raises ClosedEnvironmentError."""
    from gymnasium.error import ClosedEnvironmentError

    vec = _vec()
    vec.reset(seed=0)
    vec.close()
    vec.close()  # a second close is a no-op, as VectorEnv's
    for call, run in (("step", lambda: vec.step(np.zeros((N, 3, 2)))), ("reset", vec.reset)):
        with pytest.raises(ClosedEnvironmentError) as e:
            run()
        assert str(e.value) == f"Cannot call envs.{call}() after envs.close(): make a new vector env"


def test_too_many_environments_are_one_line_with_a_memory_estimate(monkeypatch):
    import cone_mj.core.memory as memory

    with pytest.raises(ValueError) as e:
        cone_mj.make_vec("pursuit", 10**12)  # far beyond any machine: no bad_alloc
    assert str(e.value).startswith(
        "num_envs=1000000000000 is not allowed: the environments would need about "
    )
    monkeypatch.setattr(memory, "available_bytes", lambda: 10**9)
    with pytest.raises(ValueError) as e:
        cone_mj.make_vec("pursuit", 10**7)
    assert str(e.value) == (
        "num_envs=10000000 is not allowed: the environments would need about 78.7 GB of memory "
        "(7.87 kB each) and 1 GB is available"
    )
    assert cone_mj.make_vec("pursuit", 1000).num_envs == 1000  # 7.9 MB fit


def test_the_memory_estimate_bounds_the_measured_peak():
    """A subprocess's peak resident memory growth for 3,000 environments (a reset and 3 steps) is 50-100 % of
    the estimate, on both physics."""
    import subprocess
    import sys

    probe = (
        "import sys, numpy as np, cone_mj\n"
        "def hwm():\n"
        "    return next(int(l.split()[1]) * 1024 for l in open('/proc/self/status') if "
        "l.startswith('VmHWM'))\n"
        "from cone_mj.env.batch import bytes_per_env\n"
        "v = cone_mj.make_vec('pursuit', 1, team_type=10, physics=sys.argv[1]); v.reset(seed=0)\n"
        "v.step(np.zeros(v.action_space.shape)); base = hwm(); n = 3000\n"
        "v = cone_mj.make_vec('pursuit', n, team_type=10, physics=sys.argv[1], seed=0); v.reset(seed=0)\n"
        "for _ in range(3): v.step(np.zeros(v.action_space.shape))\n"
        "print((hwm() - base) / (n * bytes_per_env(v.task, v.batch.world.model)))\n"
    )
    for physics in PHYSICS:
        out = subprocess.run(
            [sys.executable, "-c", probe, physics], capture_output=True, text=True, check=True
        )
        assert 0.5 < float(out.stdout) <= 1.0, physics
