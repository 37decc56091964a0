"""The faces under the RL libraries users pair them with: gymnasium's RecordEpisodeStatistics over make_vec
and CleanRL's logging idiom, SuperSuit's wrappers and vector conversion, and gymnasium.make after pip install
alone."""

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.wrappers.vector import RecordEpisodeStatistics  # noqa: E402

import cone_mj.env.gym  # noqa: E402, F401  (a checkout without pip install: the ids)
from tests.wheel import install_wheel  # noqa: E402

N, STEPS = 4, 120
# validation task 1 in a small arena: collisions end episodes at different steps (ends and autoresets fall in
# one step), and epochs of 40 iterations truncate the rest
VALIDATION = dict(task_id=1, arena_side=0.6, iterations=40, approach_weight=0.3, prey="braitenberg")
PURSUIT = dict(team_type=2, arena_side=1.0, iterations=5, prey="braitenberg")


def cleanrl_episodes(envs, steps=STEPS):
    """CleanRL's loop (ppo.py, gymnasium 1.x): log infos["episode"]["r"][i] and ["l"][i] where
    infos["_episode"]; returns what it logged and the (env, return, length) of every episode counted by hand
    (NEXT_STEP: the step after an end is the reset step, reward 0, not counted)."""
    rng = np.random.default_rng(5)
    envs.reset(seed=7)
    logged, counted = [], []
    ret, length, resetting = (
        np.zeros(envs.num_envs),
        np.zeros(envs.num_envs, int),
        np.zeros(envs.num_envs, bool),
    )
    for _ in range(steps):
        actions = rng.uniform(-1.2, 1.2, envs.action_space.shape)
        _, rewards, terminations, truncations, infos = envs.step(actions)
        if "episode" in infos:
            for i in range(envs.num_envs):
                if infos["_episode"][i]:
                    logged.append((i, float(infos["episode"]["r"][i]), int(infos["episode"]["l"][i])))
        ret, length = np.where(resetting, 0.0, ret + rewards), np.where(resetting, 0, length + 1)
        resetting = terminations | truncations
        counted += [(int(i), float(ret[i]), int(length[i])) for i in np.flatnonzero(resetting)]
    return logged, counted


@pytest.mark.parametrize("mode", ["vector_entry_point", "sync"])
def test_record_episode_statistics_over_make_vec_and_cleanrl_logging(mode):
    """Both gymnasium.make_vec modes (our batch, SyncVectorEnv over PursuitGymEnv) under
    RecordEpisodeStatistics:
    CleanRL's idiom logs every episode with the return and length counted by hand."""
    envs = RecordEpisodeStatistics(
        gymnasium.make_vec("cone_mj/Validation-v0", num_envs=N, vectorization_mode=mode, **VALIDATION)
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        logged, counted = cleanrl_episodes(envs)
    assert logged == counted and len(counted) > N
    assert len({length for _, _, length in counted}) > 1, "no episode ended early: the test lost its point"


def test_the_bare_vector_env_leaves_episode_to_the_wrapper():
    """Unwrapped, CleanRL's idiom finds no "episode" key; the epoch an environment reset into is
    episode_index."""
    envs = cone_mj.make_vec("validation", N, **VALIDATION)
    logged, counted = cleanrl_episodes(envs, 45)
    assert logged == [] and counted
    _, info = envs.reset(seed=0)
    assert set(info) == {"episode_index", "_episode_index"} and info["episode_index"].tolist() == [0] * N


def test_record_episode_statistics_over_gymnasium_make():
    env = gymnasium.wrappers.RecordEpisodeStatistics(gymnasium.make("cone_mj/Pursuit-v0", **PURSUIT))
    _, info = env.reset(seed=0)
    assert info == {"episode_index": 0}
    for _ in range(5):
        *_, info = env.step(env.action_space.sample())
    assert info["episode"]["l"] == 5


# -- SuperSuit
# ------------------------------------------------------------------------------------------------
def _parallel(**kw):
    from cone_mj.env.pettingzoo import PursuitParallelEnv

    return PursuitParallelEnv("pursuit", seed=0, **PURSUIT, **kw)


def _rows(obs: dict) -> np.ndarray:
    return np.stack(list(obs.values())).astype(np.float32)


def test_supersuit_wrappers_and_vector_conversion():
    """flatten_v0, dtype_v0 and frame_stack_v1 on the default Box observations, then
    pettingzoo_env_to_vec_env_v1 and concat_vec_envs_v1, across episodes: each agent's newest frame is the
    plain env's observation as float32, the older frames the steps before (zeros at reset)."""
    ss = pytest.importorskip("supersuit")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        chain = ss.frame_stack_v1(ss.dtype_v0(ss.flatten_v0(_parallel()), np.float32), 3)
        vec = ss.pettingzoo_env_to_vec_env_v1(chain)
        ref = _parallel()
        obs, _ = vec.reset(seed=3)
        blank = [np.zeros((3, 16), np.float32)] * 2
        frames = blank + [_rows(ref.reset(seed=3)[0])]
        rng = np.random.default_rng(0)
        for t in range(12):
            assert obs.shape == (3, 48) and obs.dtype == np.float32
            assert np.array_equal(obs, np.concatenate(frames[-3:], axis=1)), f"step {t}"
            actions = rng.uniform(-1, 1, (3, 2))
            obs, rewards, terminated, truncated, _ = vec.step(actions)
            new, ref_rewards, _, ref_truncated, _ = ref.step(dict(zip(ref.agents, actions, strict=True)))
            assert np.array_equal(rewards, list(ref_rewards.values())) and truncated.all() == all(
                ref_truncated.values()
            )
            frames.append(_rows(new))
            # SuperSuit's vector env resets at once (the next epoch): its stack starts again
            if truncated.all():
                frames = blank + [_rows(ref.reset()[0])]
        envs = ss.concat_vec_envs_v1(
            ss.pettingzoo_env_to_vec_env_v1(ss.frame_stack_v1(ss.dtype_v0(_parallel(), np.float32), 3)),
            2,
            num_cpus=0,
            base_class="gymnasium",
        )
        obs, _ = envs.reset(seed=0)
        for _ in range(7):
            obs, *_ = envs.step(rng.uniform(-1, 1, (6, 2)))
        assert obs.shape == (6, 48) and obs.dtype == np.float32


def test_supersuit_black_death_within_an_episode():
    """black_death_v3 takes the Box observations. (SuperSuit 3.11 ends its episode only when every agent is
    both terminated and truncated, so past our episode's end its next step reaches the env with no live agent:
    ResetNeeded. Our agents all end together, so black death has nothing to do here.)"""
    ss = pytest.importorskip("supersuit")
    env, ref = ss.black_death_v3(_parallel()), _parallel()
    obs, _ = env.reset(seed=1)
    assert all(np.array_equal(obs[a], o) for a, o in ref.reset(seed=1)[0].items())
    for _ in range(PURSUIT["iterations"]):
        actions = {a: np.array([0.7, -0.2]) for a in ref.agents}
        obs, rewards, *_ = env.step(actions)
        new, ref_rewards, *_ = ref.step(actions)
        assert all(np.array_equal(obs[a], o) for a, o in new.items()) and rewards == ref_rewards


def test_parallel_to_aec_and_back_warn_nothing():
    from pettingzoo.test import api_test
    from pettingzoo.utils.conversions import aec_to_parallel, parallel_to_aec

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        aec = parallel_to_aec(_parallel())
        aec.reset(seed=0)
        assert aec_to_parallel(aec).render_mode is None
    with warnings.catch_warnings():
        # an IR ring that sees nothing
        warnings.filterwarnings("ignore", "Observation numpy array is all zeros")
        api_test(parallel_to_aec(_parallel()), num_cycles=10)


# -- gymnasium.make after pip install alone ------------------------------------------------------------------
def test_gymnasium_make_with_only_import_gymnasium():
    """A fresh interpreter: `import gymnasium` registers the ids (the installed .pth line), and nothing of
    cone_mj or gymnasium is imported at start."""
    probe = (
        "import sys\n"
        "assert 'gymnasium' not in sys.modules and 'cone_mj' not in sys.modules\n"
        "import gymnasium\n"
        "env = gymnasium.make('cone_mj/Pursuit-v0', team_type=2, iterations=5, prey='braitenberg')\n"
        "envs = gymnasium.make_vec('cone_mj/Validation-v0', num_envs=2, task_id=1, iterations=5)\n"
        "print(env.reset(seed=0)[0]['ir'].shape, type(envs.unwrapped).__name__, "
        "envs.reset(seed=0)[0]['ir'].shape)\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd="/")
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split() == ["(3,", "8)", "PursuitVectorEnv", "(2,", "1,", "8)"]


SITE = Path(__file__).resolve().parents[2] / "cone_mj" / "env" / "site"  # the wheel's top-level files


def test_the_installed_registration_is_this_checkouts():
    """The editable install copies cone_mj/env/site/ to site-packages: a stale copy says to reinstall."""
    import importlib.util

    spec = importlib.util.find_spec("cone_mj_registration")
    again = "run .venv/bin/python -m pip install --no-deps -e ."
    assert spec is not None, f"cone_mj_registration is not installed: {again}"
    for name in ("cone_mj_registration.py", "cone_mj_registration.pth"):
        assert Path(spec.origin).with_name(name).read_text() == (SITE / name).read_text(), (
            f"{name} is stale: {again}"
        )
    assert (SITE / "cone_mj_registration.pth").read_text() == (
        "import cone_mj_registration; cone_mj_registration.install()\n"
    )


def test_the_installed_ids_are_cone_mj_env_gyms(monkeypatch):
    """The .pth's registration and cone_mj.env.gym's (a checkout without pip install) make the same calls."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("registration_source", SITE / "cone_mj_registration.py")
    shim = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(shim)

    class Recorder:
        def __init__(self):
            self.registry, self.calls = {}, []

        def register(self, *args, **kwargs):
            self.calls.append((args, kwargs))

    by_shim, by_gym = Recorder(), Recorder()
    shim.register(by_shim)
    monkeypatch.setattr(cone_mj.env.gym, "gymnasium", by_gym)
    cone_mj.env.gym.register()
    assert by_shim.calls == by_gym.calls and len(by_gym.calls) == len(cone_mj.env.gym.ENV_IDS) == 2


def test_a_wheel_install_registers_on_import_gymnasium(tmp_path):
    """The built wheel alone (installed into a directory whose .pth lines run, as site-packages'):
    gymnasium.make finds the ids with only `import gymnasium`, and makes the wheel's cone_mj."""
    import sysconfig

    _, target = install_wheel(tmp_path)
    assert (target / "cone_mj_registration.pth").is_file() and (target / "cone_mj_registration.py").is_file()
    probe = (
        "import sys, site\n"
        f"sys.path.append({sysconfig.get_paths()['purelib']!r})  # the dependencies, none of its .pth lines\n"
        f"site.addsitedir({str(target)!r})\n"
        "import gymnasium\n"
        "env = gymnasium.make('cone_mj/Pursuit-v0', team_type=2, iterations=5, prey='braitenberg')\n"
        "env.reset(seed=0)\n"
        "print(sys.modules[type(env.unwrapped).__module__].__file__)\n"
    )
    out = subprocess.run([sys.executable, "-S", "-c", probe], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == str(target / "cone_mj" / "env" / "gym.py")
