"""A shared policy's team scored as summary.json's `test` scores a genotype team: the run's evaluator, its
held-out lifetimes (core/seeds.heldout_seeds) and starts, the capture fitness of experiment/summary.team_test.

A policy here is any function from the predators' own observations (N, N_IR + N_LIGHT) float32 rows (IR then
light, the training agents' rows) to their wheel commands (N, 2): a trained SB3 policy's deterministic
action (`sb3_actions`) or an outside RL loop's own. `PolicyTeam` makes it a batched predator controller, so
the evaluator rolls it out exactly as it rolls out a team's nets. No torch or SB3 is imported here.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from cone_mj.core.seeds import heldout_seeds, validation_seeds

Policy = Callable[[np.ndarray], np.ndarray]  # (N, observation) float32 -> (N, 2) wheel commands


def agent_rows(ir: np.ndarray, light: np.ndarray) -> np.ndarray:
    """Each predator's own observation (B, n, N_IR + N_LIGHT), IR then light, as float32 rows (B * n, ...)."""
    rows = np.concatenate([ir, light], axis=-1)
    return rows.reshape(-1, rows.shape[-1]).astype(np.float32)


class PolicyTeam:
    """Every predator of every simulation driven by one shared `policy` on its own IR and light readings."""

    def __init__(self, policy: Policy):
        self.policy = policy

    def reset(self, seeds=None) -> None:
        """A policy of observations alone keeps no state between epochs (the noise seeds are not used)."""

    def act(self, obs, t: int) -> np.ndarray:
        ir = obs.predator_ir
        out = np.asarray(self.policy(agent_rows(ir, obs.light)), dtype=np.float64)
        return out.reshape(ir.shape[0], ir.shape[1], 2)


def sb3_actions(policy) -> Policy:
    """An SB3 policy's deterministic action (the Gaussian's mean, clipped to [-1, 1] by SB3's predict)."""

    def act(rows: np.ndarray) -> np.ndarray:
        return policy.predict(rows, deterministic=True)[0]

    return act


def lifetimes_test(plan, make_team: Callable[[int], object], seeds) -> dict:
    """The team `make_team(B)` (a batched controller of B simulations) on lifetimes `seeds` of the plan's
    evaluator: summary.json's `test` fields, as team_test computes them for a genotype team."""
    from cone_mj.experiment.summary import held_out_fields

    result = plan.factory().evaluate_controllers(lambda team_idx: make_team(len(team_idx)), seeds)
    return held_out_fields(result)


def policy_test(plan, policy: Policy) -> dict:
    """A shared policy's team on the run's held-out lifetimes: summary.json's `test`."""
    return lifetimes_test(plan, lambda b: PolicyTeam(policy), heldout_seeds(plan.seed))


def policy_validation(plan, policy: Policy) -> dict | None:
    """A shared policy's team on the run's validation lifetimes (as the built-ins choose their best team);
    None when the method validates on none."""
    n = int(plan.params.validation_lifetimes)
    return lifetimes_test(plan, lambda b: PolicyTeam(policy), validation_seeds(plan.seed, n)) if n else None
