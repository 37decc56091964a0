"""IPPO training: one PPO policy (stable-baselines3) shared by every predator, each on its own observation.

The run's budget is `steps` environment steps (one iteration of one world, every predator acting once: SB3
counts n_predators agent steps for it); training ends at the first rollout end at or past it. The steps are
reported in `rows` rows (protocol.generations of them, as a built-in run's generations): the training
lifetimes that ended in them, and the policy's score on the run's validation lifetimes, by which the policy
kept is chosen, as the built-ins choose their best team. One thread (torch and mujoco.batch): one core.
"""

from __future__ import annotations

import copy
import time

import numpy as np

from cone_mj.core.optional import needs
from cone_mj.core.outside_presets import IPPO_PPO, IPPO_WORLDS
from cone_mj.core.seeds import method_rng
from cone_mj.experiment.rl.scoring import policy_validation, sb3_actions

WORLDS, PPO = IPPO_WORLDS, IPPO_PPO  # the batch's worlds and SB3 PPO's keywords (ppo.<name>=)


def sb3_seed(seed: int) -> int:
    """The torch/SB3 seed of a run seed (SB3 seeds numpy's legacy RNG too, which takes 32 bits): from the
    method's own stream (core/seeds.method_rng)."""
    return int(method_rng(seed).integers(2**31))


class Rows:
    """The run's metrics rows, one per 1/`n` of the budget, and the policy kept (its best validation)."""

    def __init__(self, plan, steps: int, n: int, record, n_predators: int):
        self.plan, self.record, self.n_predators = plan, record, n_predators
        self.bounds = [steps * (g + 1) / n for g in range(n)]
        self.generation, self.done_steps, self.lifetimes = 0, 0, 0
        self.fitness, self.capture = [], []
        self.best, self.best_state, self.best_generation = None, None, -1
        self._clock = time.perf_counter()

    def collect(self, infos) -> None:
        for k in range(0, len(infos), self.n_predators):
            life = infos[k].get("lifetime")
            if life is not None:
                self.fitness.append(life["fitness"])
                self.capture.append(life["capture_fitness"])

    def due(self, env_steps: int) -> bool:
        return self.generation < len(self.bounds) and env_steps >= self.bounds[self.generation]

    def row(self, policy, env_steps: int) -> dict:
        """Write the row ending at env_steps (the policy as it is now, validated) and keep the best policy."""
        val = policy_validation(self.plan, sb3_actions(policy))
        score = None if val is None else val["fitness"]
        if score is not None and (self.best is None or score > self.best):
            self.best, self.best_generation = score, self.generation
            self.best_state = copy.deepcopy(policy.state_dict())
        fit, cap, now = self.fitness, self.capture, time.perf_counter()
        row = {
            "generation": self.generation,
            "best_fitness": max(fit, default=None),
            "mean_fitness": float(np.mean(fit)) if fit else None,
            "max_capture_fitness": max(cap, default=None),
            "mean_capture_fitness": float(np.mean(cap)) if cap else None,
            "validation_fitness": score,
            "validation_capture_fitness": None if val is None else val["capture_fitness"],
            "validation_evaluations": 0 if val is None else val["lifetimes"],
            "evaluations": len(fit),  # training lifetimes (n_epochs episodes of a world) that ended
            "total_evaluations": self.lifetimes + len(fit),
            "iterations": env_steps - self.done_steps,  # environment steps in this row
            "seconds": now - self._clock,
            "run_best_fitness": self.best,
            "env_steps": env_steps,
        }
        self.record(row)
        self.generation, self.done_steps, self.lifetimes = (
            self.generation + 1,
            env_steps,
            row["total_evaluations"],
        )
        self.fitness, self.capture, self._clock = [], [], now
        return row


def require() -> None:
    """Import what training needs (the `rl` extra): a missing one is one line, before anything is written."""
    with needs("cone_mj.experiment.ippo"):
        import stable_baselines3  # noqa: F401
        import torch  # noqa: F401

        from cone_mj.experiment.rl import agents  # noqa: F401


def train(
    plan, steps: int, *, worlds: int = WORLDS, ppo: dict | None = None, record=None, rows: int | None = None
):
    """Train a shared PPO policy on the plan's task for `steps` environment steps; returns (model, info):
    the model holds the policy kept, info its choice and the training's own measurements."""
    with needs("cone_mj.experiment.ippo"):
        import torch
        from stable_baselines3 import PPO as SB3PPO
        from stable_baselines3.common.callbacks import BaseCallback
        from stable_baselines3.common.vec_env import VecNormalize

        from cone_mj.experiment.rl.agents import AgentsVecEnv

    torch.set_num_threads(1)
    kwargs = {**PPO, **(ppo or {})}
    net_arch = kwargs.pop("net_arch")
    env = AgentsVecEnv(plan.factory, worlds, plan.factory.n_epochs, plan.seed)
    n_pred = env.n_predators
    venv = VecNormalize(env, norm_obs=False, norm_reward=True, gamma=kwargs["gamma"])
    model = SB3PPO(
        "MlpPolicy",
        venv,
        seed=sb3_seed(plan.seed),
        device="cpu",
        verbose=0,
        policy_kwargs=dict(net_arch=list(net_arch)),
        **kwargs,
    )
    table = Rows(plan, steps, rows or plan.generations, record or (lambda row: None), n_pred)
    total = steps * n_pred

    class Report(BaseCallback):
        def _on_step(self) -> bool:
            table.collect(self.locals["infos"])
            return True

        def _on_rollout_end(self) -> None:
            env_steps = self.num_timesteps // n_pred
            if self.num_timesteps < total and table.due(env_steps):
                table.row(self.model.policy, env_steps)

    wall, cpu = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=total, callback=Report())
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    env_steps = model.num_timesteps // n_pred
    table.row(model.policy, env_steps)  # the final policy's row
    kept = "the final policy"
    if table.best_state is not None:
        model.policy.load_state_dict(table.best_state)
        kept = f"validation on {plan.params.validation_lifetimes} lifetimes"
    info = {
        "best": (table.best, table.best_generation, kept),
        "env_steps": env_steps,
        "agent_steps": int(model.num_timesteps),
        "train_wall_seconds": wall,
        "train_cpu_seconds": cpu,
        "env_steps_per_cpu_second": env_steps / cpu if cpu > 0 else None,
    }
    venv.close()
    return model, info
