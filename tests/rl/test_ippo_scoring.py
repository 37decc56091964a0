"""IPPO's held-out scoring (issue 39): a policy's team scored through the evaluator as team_test scores a
genotype team (equal for a genotype team), the training worlds agree with that path (and with SuperSuit's
recipe over the PettingZoo face), and a file that is not a saved policy is one line naming it."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from cone_mj.control import PredatorNet  # noqa: E402
from cone_mj.core.seeds import evaluation_seeds, heldout_seeds  # noqa: E402
from cone_mj.core.sensor_layout import LIGHT_ANGLES_DEG  # noqa: E402
from cone_mj.experiment.cli import validate  # noqa: E402
from cone_mj.experiment.rl.agents import AgentsVecEnv  # noqa: E402
from cone_mj.experiment.rl.policy_file import load_policy  # noqa: E402
from cone_mj.experiment.rl.scoring import lifetimes_test, policy_test, sb3_actions  # noqa: E402
from cone_mj.experiment.rl.training import train  # noqa: E402
from cone_mj.experiment.summary import team_test  # noqa: E402

# team type 2 in a small arena with the approach term, 2 epochs of 50 iterations: the light chaser below
# captures in every held-out lifetime
WORLD = ["protocol=smoke", "task.team_type=2", "protocol.n_epochs=2", "protocol.iterations=50"]
WORLD += ["protocol.arena_side=0.7", "protocol.approach_weight=0.3"]
_LIGHT = np.radians(LIGHT_ANGLES_DEG)


@pytest.fixture(scope="module")
def plan():
    return validate(WORLD)[1]


def light_chaser(rows: np.ndarray) -> np.ndarray:
    """A policy of a predator's own rows (IR then light): turn to the brightest light sensor, else go on."""
    ir, light = rows[:, :8].astype(float), rows[:, 8:].astype(float)
    seen = light.max(axis=1) > 0
    err = _LIGHT[np.argmax(light, axis=1)]
    blocked = (ir[:, 1:5].max(axis=1) > 0.3) & ~seen
    turn = np.where(blocked, 1.0, np.where(seen, np.clip(2 * err / np.pi, -1, 1), 0.3))
    forward = np.where(blocked, 0.0, np.where(seen, np.clip(np.cos(err), 0, 1), 1.0))
    cmd = np.stack([forward - turn, forward + turn], axis=1)
    return cmd / np.maximum(1.0, np.abs(cmd).max(axis=1, keepdims=True))


def test_a_genotype_team_scored_as_a_policy_team_is_team_test(plan):
    """lifetimes_test, the scorer of a policy's team, gives summary.json's test of a team's nets exactly."""
    team = np.random.default_rng(1).uniform(-1, 1, (3, 144))
    nets = lifetimes_test(plan, lambda b: PredatorNet(np.repeat(team[None], b, axis=0)), heldout_seeds(0))
    assert nets == team_test(plan, team)


def env_path(plan, policy) -> dict:
    """`policy` on the training worlds (AgentsVecEnv) set on the held-out seeds: one lifetime per world."""
    seeds = heldout_seeds(plan.seed)
    env = AgentsVecEnv(plan.factory, len(seeds), plan.factory.n_epochs, plan.seed, lambda lifetime: seeds)
    obs, lives = env.reset(), {}
    while len(lives) < len(seeds):
        obs, _, _, infos = env.step(policy(obs))
        for i in range(len(seeds)):
            lives.setdefault(i, infos[i * env.n_predators].get("lifetime"))
            lives = {k: v for k, v in lives.items() if v is not None}
    env.close()
    return {
        "capture_per_lifetime": [lives[i]["capture_fitness"] for i in range(len(seeds))],
        "fitness": float(np.mean([lives[i]["fitness"] for i in range(len(seeds))])),
    }


def test_the_training_worlds_agree_with_the_scoring_path(plan):
    """The same policy on the training worlds and through the evaluator: the same capture in every held-out
    lifetime, the same fitness (summed in another order: to 1e-12)."""
    scored = policy_test(plan, light_chaser)
    assert scored["lifetimes_with_capture"] == 10  # captures to agree on
    played = env_path(plan, light_chaser)
    assert played["capture_per_lifetime"] == scored["capture_per_lifetime"]
    assert played["fitness"] == pytest.approx(scored["fitness"], rel=1e-12)
    model, _ = train(plan, 200, worlds=2, ppo=dict(n_steps=50, batch_size=150, n_epochs=1), rows=1)
    learned = sb3_actions(model.policy)  # a trained policy too (batches of other sizes in the two paths)
    scored, played = policy_test(plan, learned), env_path(plan, learned)
    assert played["capture_per_lifetime"] == scored["capture_per_lifetime"]
    assert played["fitness"] == pytest.approx(scored["fitness"], rel=1e-12)


def test_the_agents_are_supersuits_parameter_sharing_recipe(plan):
    """One world's agents step as SuperSuit's pettingzoo_env_to_vec_env_v1 over the PettingZoo face (the
    standard parameter-sharing recipe): the same rows and rewards, across an episode's end."""
    ss = pytest.importorskip("supersuit")
    from cone_mj.env.pettingzoo import PursuitParallelEnv

    short = validate([*WORLD, "protocol.iterations=6"])[1]
    f = short.factory
    kw = dict(prey=f.prey, **dict(f.selector), **dict(f.overrides))
    ref = ss.pettingzoo_env_to_vec_env_v1(ss.dtype_v0(PursuitParallelEnv(f.task, seed=5, **kw), np.float32))
    env = AgentsVecEnv(f, 1, f.n_epochs, 0, lambda lifetime: [5])
    rows, (expected, _) = env.reset(), ref.reset(seed=5)
    rng = np.random.default_rng(0)
    for t in range(12):  # two episodes of 6 iterations: one lifetime
        assert np.array_equal(rows, expected), f"step {t}"
        actions = rng.uniform(-1, 1, (3, 2)).astype(np.float32)
        rows, rewards, dones, _ = env.step(actions)
        expected, ref_rewards, terminated, truncated, _ = ref.step(actions.astype(np.float64))
        assert np.array_equal(rewards, np.float32(ref_rewards)) and list(dones) == list(
            terminated | truncated
        )
    assert dones.all()


def test_training_lifetimes_are_the_run_seeds_training_seeds():
    """World i's lifetime L is epochs 0.. of evaluation_seeds(seed, L, 0, worlds)[i], never held out."""
    short = validate([*WORLD, "protocol.iterations=6", "seed=3"])[1]
    env = AgentsVecEnv(short.factory, 4, 2, short.seed)
    env.reset()
    for lifetime in range(3):
        seeds = evaluation_seeds(3, lifetime, 0, 4)
        assert env.worlds.batch.seeds.tolist() == seeds.tolist()
        assert not set(seeds.tolist()) & set(heldout_seeds(3).tolist())
        for _ in range(12):  # two episodes of 6 iterations
            env.step(np.zeros((12, 2), np.float32))


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A policy file of another observation space (a PPO on a gymnasium env of 5 observations)."""
    import gymnasium
    from stable_baselines3 import PPO

    path = tmp_path_factory.mktemp("policies") / "pendulum.zip"
    env = gymnasium.wrappers.TimeLimit(gymnasium.make("Pendulum-v1").unwrapped, 10)
    PPO("MlpPolicy", env, n_steps=16, batch_size=16, device="cpu").save(path)
    return path


@pytest.mark.parametrize(
    "write,why",
    [
        (None, "there is no such file"),
        (lambda p, good: p.write_bytes(b""), "it is not a saved PPO ("),
        (lambda p, good: p.write_text("not a policy\n"), "it is not a saved PPO ("),
        (
            lambda p, good: p.write_bytes(good.read_bytes()[: good.stat().st_size // 2]),
            "it is not a saved PPO (",
        ),
        (lambda p, good: p.write_bytes(good.read_bytes()), "it maps Box("),
    ],
    ids=["missing", "empty", "text", "cut-in-half", "another-observation-space"],
)
def test_a_file_that_is_not_a_policy_is_one_line(tmp_path, saved, write, why):
    path = tmp_path / "policy.zip"
    if write is not None:
        write(path, saved)
    with pytest.raises(ValueError) as e:
        load_policy(path)
    line = str(e.value)
    assert line.startswith(f"policy file {path} is not allowed: {why}") and "\n" not in line, line
    assert line.endswith("as cone_mj.experiment.ippo writes (policy.zip)")
