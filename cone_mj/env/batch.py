"""N episode streams of one task stepped together in one mujoco.batch, with the fast evaluator's world code.

Stream i with seed s runs epochs 0, 1, 2, ... of evaluation seed s, exactly as a dm_control environment loaded
with seed s does episode after episode: placement, prey, sensing, capture and scoring are the evaluator's
(BatchSim, World, iteration.begin/finish, Scorer). Streams start their episodes independently, so their
iteration counters need not be in step. No gymnasium here: the Gymnasium face is cone_mj.env.vector.
"""

from __future__ import annotations

import mujoco
import numpy as np

from cone_mj.control.prey import make_prey
from cone_mj.core import checks
from cone_mj.core.memory import check_fits, size_text
from cone_mj.core.seeds import epoch_streams, prey_noise_seeds
from cone_mj.env.observation import observation_arrays, observation_specs, state_bound
from cone_mj.tasks.fitness import Scorer
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world import iteration
from cone_mj.world.sim import BatchSim
from cone_mj.world.world import World

# an environment's observation is held about this many times over in a step (sensing, the arrays, the copies
# returned); measured peaks were 0.85-0.9 of the estimate on both physics (team types 2 and 10)
OBSERVATION_COPIES = 10


def bytes_per_env(spec: TaskSpec, model: mujoco.MjModel) -> int:
    """Memory one environment of a batch needs: its mujoco.batch state and sensors, and its observations."""
    state = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_INTEGRATION) + model.nsensordata
    observation = sum(int(np.prod(s.shape)) for s in observation_specs(spec).values())
    return 8 * (state + OBSERVATION_COPIES * observation)


def check_envs_fit(spec: TaskSpec, model: mujoco.MjModel, n: int, available: int | None = None) -> None:
    """One line (a CheckError on num_envs) when n environments need more memory than is available."""
    each = bytes_per_env(spec, model)
    check_fits("num_envs", n, n * each, "the environments", f"{size_text(each)} each", available)


class EpisodeBatch:
    """The episodes of n streams on one BatchSim.

    The prey policy is reset with all n noise seeds whenever any stream starts an episode, so it must keep
    no per-episode state but its seeds (the shipped evolved net and the Braitenberg prey keep none), and it
    is given the iteration t as an int when the streams are in step, else one per stream (n,).
    """

    def __init__(self, spec: TaskSpec, n: int, *, prey=None, nthread: int = 1):
        self.spec, self.n = spec, checks.integer("num_envs", n, 1)
        self.world = World(spec.world)
        check_envs_fit(spec, self.world.model, self.n)
        self.sim = BatchSim(self.world.model, n, nthread=checks.integer("nthread", nthread, 0))
        self.prey = make_prey(prey)
        self.scorer = Scorer(spec, n)
        self.high = state_bound(spec)
        self.seeds = np.zeros(n, np.uint64)
        self.episode = np.full(n, -1)  # the epoch each stream is in
        self.t = np.zeros(n, dtype=np.int64)  # iterations done in the current episode
        self.noise = np.zeros(n, np.uint64)
        self.captured = np.zeros((n, spec.n_prey))  # the last iteration's capture decision
        self.obs = None  # the world Observation of the current states

    def reseed(self, ids, seeds: list) -> None:
        """Streams ids restart at epoch 0 of the given seeds (non-negative integers below 2**64) at their next
        start."""
        self.seeds[ids] = np.array([checks.seed("seed", s) for s in seeds], dtype=np.uint64)
        self.episode[ids] = -1

    def start(self, ids: np.ndarray | None = None) -> None:
        """Streams ids (None: all) begin their next episode; call observe() before reading the observation."""
        idx = np.arange(self.n) if ids is None else np.asarray(ids)
        self.episode[idx] += 1
        streams = [epoch_streams(self.seeds[i], self.episode[i]) for i in idx]
        starts = np.stack([self.world.sample_starts(rng) for rng, _ in streams])
        self.noise[idx] = [noise for _, noise in streams]
        self.world.place(self.sim, starts, ids)
        self.prey.reset(prey_noise_seeds(self.noise))
        self.scorer.restart(idx)
        self.t[idx] = 0
        self.captured[idx] = 0.0

    def advance(self, predator_cmd: np.ndarray, ids: np.ndarray | None = None):
        """One iteration of streams ids (None: all) under predator_cmd (n, n_predators, 2), from the states
        observe() last saw; returns reward (n,) (the mean over predators, as the dm_control face's),
        terminated and truncated (n,); the other streams stay as they are and get 0, False, False."""
        s, world = self.spec, self.world
        t = int(self.t[0]) if (self.t == self.t[0]).all() else self.t
        start = iteration.begin(world, self.sim, predator_cmd, self.prey.act(self.obs, t))
        self.sim.step(s.world.n_substeps, ids)
        info = iteration.finish(world, self.sim, start, s.rule, s.k, s.capture_eps, ids)
        reward = self.scorer.update(
            t, info.captured, info.moved, info.proximity if s.approach_weight > 0 else None
        ).mean(axis=1)
        stepped = np.ones(self.n, bool) if ids is None else np.isin(np.arange(self.n), ids)
        self.t[stepped] += 1
        self.captured[stepped] = info.captured[stepped]
        terminated, truncated = self.scorer.endings(self.t)
        return np.where(stepped, reward, 0.0), terminated & stepped, truncated & stepped

    def observe(self) -> None:
        """The world observation of every stream's current state (after its step or its placement)."""
        self.obs = self.world.observe(self.sim)

    def observation(self):
        """Every stream's environment observation (n, ...), as the dm_control face gives one."""
        return observation_arrays(self.obs, self.captured, self.high)
