"""The default settings of the outside algorithms cone_mj ships (IPPO), in one home: the trainer runs with
them and the leaderboard labels a run at them by its name alone."""

from __future__ import annotations

IPPO_WORLDS = 32  # worlds in the training batch (x n_predators agents)
IPPO_PPO = dict(  # SB3 PPO's keywords (ppo.<name>= on the command line); net_arch: the policy and value MLPs
    n_steps=256,
    batch_size=4096,
    n_epochs=5,
    learning_rate=3e-4,
    gamma=0.99,
    gae_lambda=0.95,
    clip_range=0.2,
    ent_coef=0.0,
    vf_coef=0.5,
    max_grad_norm=0.5,
    net_arch=[64, 64],
)
IPPO_THREADS = 1  # torch threads: one core, as a built-in run's evaluator
PRESETS = {"ippo": {"worlds": IPPO_WORLDS, "ppo": IPPO_PPO, "threads": IPPO_THREADS}}
