"""A saved IPPO policy read back: a stable-baselines3 PPO .zip (`model.save`) whose policy maps a predator's
own observation to its two wheel commands; any other file is one line naming it and what is allowed."""

from __future__ import annotations

import warnings
from pathlib import Path

from cone_mj.core.checks import one_line
from cone_mj.core.layout import N_IR, N_LIGHT
from cone_mj.core.optional import needs

POLICY = "policy.zip"  # the trained policy, beside the run directory's summary.json
WIDTH = N_IR + N_LIGHT  # a predator's own observation: its IR then its light readings


def allowed() -> str:
    return (
        f"give a stable-baselines3 PPO .zip (model.save) of a policy from ({WIDTH},) observations to (2,) "
        f"wheel commands, as cone_mj.experiment.ippo writes ({POLICY})"
    )


def load_policy(path):
    """The SB3 policy saved in `path` (on the CPU); ValueError (one line) when the file is not one."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"policy file {path} is not allowed: there is no such file; {allowed()}")
    with needs("cone_mj.experiment.ippo"):
        from gymnasium import spaces
        from stable_baselines3 import PPO
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # SB3's warnings about a file's versions or its lost parts
            model = PPO.load(path, device="cpu")
    except Exception as e:  # a file SB3 cannot read, whatever the reason, is not a policy
        raise ValueError(
            f"policy file {path} is not allowed: it is not a saved PPO ({one_line(e)}); {allowed()}"
        ) from None
    obs, act = model.observation_space, model.action_space
    if not (
        isinstance(obs, spaces.Box)
        and obs.shape == (WIDTH,)
        and isinstance(act, spaces.Box)
        and act.shape == (2,)
    ):
        raise ValueError(
            f"policy file {path} is not allowed: it maps {obs} observations to {act} actions; {allowed()}"
        )
    return model.policy
