"""PPO (stable-baselines3) on validation task 1 through the vector env: one predator must collide with the
prey.

N environments in one mujoco.batch (cone_mj.make_vec) behind SB3's VecEnv API (cone_mj.env.sb3), rewards
normalised (VecNormalize: the capture step pays the iterations left, up to T - 1). Every `--eval-every` steps
the deterministic policy meets the same held-out episodes (seeds 10,000 + i, epoch 0); the learning curve is
their capture rate against the environment steps, beside the training episodes' capture rate and the
hand-written heuristic predator and random wheels on the held-out episodes. Needs the `rl` extra (`pip install
-e '.[rl]'`, torch on CPU is enough). It writes under runs/ unless told otherwise (`--out`); `--smoke` runs it
at its smallest scale (seconds: tests/test_docs_snippets.py). The figure of docs/interfaces.md:

    python examples/ppo_validation1.py --steps 1200000 --eval-every 60000 --out docs/img/ppo_validation1.png
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import cone_mj
from cone_mj.control import HeuristicPredator
from cone_mj.env import as_observation

REQUIRES = ("stable_baselines3", "torch")  # beyond cone_mj's own dependencies (the `rl` extra)
EVAL_SEED = 10_000
OUT = "runs/examples/ppo_validation1.png"  # the default --out: never the committed docs/img/
# --smoke: the smallest run that goes through every step (a rollout, an update, a held-out evaluation, the
# figure)
SMOKE = dict(
    steps=256,
    envs=4,
    n_steps=32,
    batch_size=64,
    n_epochs=1,
    iterations=20,
    arena_side=0.6,
    eval_every=128,
    eval_episodes=4,
)
TASK = dict(task_id=1, arena_side=1.5, iterations=150, physics="planar")  # the world of this example


def held_out_capture(policy, n_episodes: int, task: dict) -> float:
    """Fraction of the held-out episodes (epoch 0 of seeds EVAL_SEED + i) that `policy(obs, t)` ends by a
    capture."""
    envs = cone_mj.make_vec("validation", n_episodes, **task)
    obs, _ = envs.reset(seed=EVAL_SEED)
    ended, caught = np.zeros(n_episodes, bool), np.zeros(n_episodes, bool)
    for t in range(task["iterations"]):
        obs, _, terminated, truncated, _ = envs.step(policy(obs, t))
        caught |= terminated & ~ended
        ended |= terminated | truncated
        if ended.all():
            break
    return float(caught.mean())


def baselines(n_episodes: int, task: dict) -> dict:
    heuristic = HeuristicPredator()
    heuristic.reset(np.arange(n_episodes, dtype=np.uint64))
    rng = np.random.default_rng(0)
    return {
        "heuristic": held_out_capture(lambda o, t: heuristic.act(as_observation(o, 1), t), n_episodes, task),
        "random": held_out_capture(lambda o, t: rng.uniform(-1, 1, (n_episodes, 1, 2)), n_episodes, task),
    }


def train(args) -> dict:
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from cone_mj.env.sb3 import SB3VecEnv

    torch.set_num_threads(1)
    task = dict(TASK, arena_side=args.arena_side, iterations=args.iterations)
    venv = VecNormalize(
        VecMonitor(SB3VecEnv(cone_mj.make_vec("validation", args.envs, seed=args.seed, **task))),
        gamma=args.gamma,
    )
    model = PPO(
        "MultiInputPolicy",
        venv,
        n_steps=args.n_steps,
        batch_size=args.batch_size,
        n_epochs=args.n_epochs,
        learning_rate=args.lr,
        gamma=args.gamma,
        ent_coef=0.0,
        seed=args.seed,
        verbose=0,
        device="cpu",
        policy_kwargs=dict(net_arch=[64, 64]),
    )

    def policy(obs, t):
        action, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
        return action

    curve = dict(steps=[], held_out=[], train_steps=[], train_capture=[])

    class Curve(BaseCallback):
        """The capture rate of the last `window` training episodes after every rollout, and of the held-out
        episodes every eval_every steps (at a rollout's start: after the update that preceded it)."""

        window = 200

        def __init__(self):
            super().__init__()
            self.recent: list[bool] = []
            self.next_eval = args.eval_every

        def _on_step(self) -> bool:
            for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
                if done:
                    self.recent = [*self.recent[1 - self.window :], bool(info["is_success"])]
            return True

        def _on_rollout_end(self) -> None:
            if len(self.recent) == self.window:
                curve["train_steps"].append(self.num_timesteps)
                curve["train_capture"].append(float(np.mean(self.recent)))

        def _on_rollout_start(self) -> None:
            if self.num_timesteps >= self.next_eval:
                curve["steps"].append(self.num_timesteps)
                curve["held_out"].append(held_out_capture(policy, args.eval_episodes, task))
                last = curve["train_capture"][-1] if curve["train_capture"] else float("nan")
                print(
                    f"{self.num_timesteps:>8} steps: held-out capture {curve['held_out'][-1]:.2f}, "
                    f"last {self.window} training episodes {last:.2f}",
                    flush=True,
                )
                self.next_eval += args.eval_every

    curve["steps"].append(0)
    curve["held_out"].append(held_out_capture(policy, args.eval_episodes, task))
    wall, cpu = time.perf_counter(), time.process_time()
    model.learn(total_timesteps=args.steps, callback=Curve())
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    curve["steps"].append(model.num_timesteps)
    curve["held_out"].append(held_out_capture(policy, args.eval_episodes, task))
    return dict(
        curve=curve,
        task=task,
        wall_s=wall,
        cpu_s=cpu,
        total_steps=int(model.num_timesteps),
        args={k: v for k, v in vars(args).items() if k not in ("out", "smoke")},
    )


def plot(result: dict, base: dict, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = result["curve"]
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    ax.plot(
        c["train_steps"],
        c["train_capture"],
        color="0.6",
        lw=1,
        label="PPO, last 200 training episodes (stochastic)",
    )
    ax.plot(
        c["steps"],
        c["held_out"],
        "o-",
        color="C0",
        label=f"PPO, {result['args']['eval_episodes']} held-out episodes (deterministic)",
    )
    ax.axhline(base["heuristic"], color="C2", ls="--", label=f"heuristic predator ({base['heuristic']:.2f})")
    ax.axhline(base["random"], color="C3", ls=":", label=f"random wheels ({base['random']:.2f})")
    t = result["task"]
    ax.set(
        xlabel="environment steps",
        ylabel="capture rate (episodes ended by a collision)",
        ylim=(-0.02, 1.02),
        title=f"PPO on validation task 1 ({t['physics']}, {t['arena_side']} m arena, T = {t['iterations']})",
    )
    ax.legend(fontsize=8, loc="center right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out)
    print(f"wrote {out}")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=400_000)
    p.add_argument("--envs", type=int, default=64)
    p.add_argument("--n-steps", type=int, default=128, help="PPO rollout length per environment")
    p.add_argument("--batch-size", type=int, default=1024)
    p.add_argument("--n-epochs", type=int, default=5)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--arena-side", type=float, default=TASK["arena_side"])
    p.add_argument("--iterations", type=int, default=TASK["iterations"])
    p.add_argument("--eval-every", type=int, default=40_000)
    p.add_argument("--eval-episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=OUT, help=f"the PNG; its data go next to it as .json (default {OUT})")
    p.add_argument(
        "--smoke",
        action="store_true",
        help="the smallest scale, seconds: "
        + " ".join(f"--{k.replace('_', '-')} {v}" for k, v in SMOKE.items()),
    )
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    if args.smoke:
        for key, value in SMOKE.items():
            setattr(args, key, value)
    result = train(args)
    task = result["task"]
    base = baselines(args.eval_episodes, task)
    steps_per_s = result["total_steps"] / result["wall_s"]
    print(
        f"{result['total_steps']} steps in {result['wall_s']:.0f} s wall ({steps_per_s:.0f} steps/s, "
        f"{result['cpu_s']:.0f} s CPU); held-out capture {result['curve']['held_out'][0]:.2f} -> "
        f"{result['curve']['held_out'][-1]:.2f} (heuristic {base['heuristic']:.2f}, random "
        f"{base['random']:.2f})"
    )
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(
        json.dumps(dict(result, baselines=base, steps_per_s=steps_per_s), indent=1) + "\n"
    )
    plot(result, base, out)
    return result


if __name__ == "__main__":
    main()
