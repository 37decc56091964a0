"""The dm_control face of the world: `cone_mj.load(task, ...) -> control.Environment`.

One episode = one epoch. The agent commands the predators' wheels; the prey
policy is part of the environment. Placement, sensors, capture and scoring
are the very functions the fast evaluator runs.
"""

from __future__ import annotations

import collections

import mujoco
import numpy as np
from dm_control.mujoco import engine
from dm_control.mujoco.wrapper import core as mj_core
from dm_control.rl import control
from dm_env import specs

from cone_mj.control.prey import make_prey
from cone_mj.tasks.fitness import Scorer
from cone_mj.tasks.registry import get_task
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world import iteration
from cone_mj.world.sim import DataSim
from cone_mj.world.world import Observation, World, epoch_streams


class Physics(engine.Physics):
    """MuJoCo physics stepped with plain mj_step, exactly as mujoco.batch steps it."""

    legacy_step = False

    def after_reset(self):
        mujoco.mj_forward(self.model.ptr, self.data.ptr)

    def sim(self) -> DataSim:
        return DataSim(self.model.ptr, self.data.ptr)


class PursuitTask(control.Task):
    """Predators against the environment's prey for one epoch per episode.

    Episode k of an environment made with seed s is epoch k of evaluation
    seed s in the fast evaluator, so both give the same trajectory.
    """

    def __init__(self, spec: TaskSpec, world: World, prey, seed: int):
        self.spec, self.world, self.prey = spec, world, prey
        self.seed, self.episode = int(seed), -1
        self._scorer = self._obs = self._start = self._info = None
        self._reward, self.t = 0.0, 0

    @property
    def noise_seed(self) -> np.uint64:
        """The current epoch's controller noise seed, as the evaluator gives its predators."""
        return epoch_streams(self.seed, self.episode)[1]

    # -- dm_control Task API -------------------------------------------------
    def initialize_episode(self, physics: Physics) -> None:
        self.episode += 1
        rng, noise_seed = epoch_streams(self.seed, self.episode)
        sim = physics.sim()
        self.world.place(sim, self.world.sample_starts(rng)[None])
        self.prey.reset(np.array([noise_seed], np.uint64) ^ np.uint64(0x5EED))
        self._scorer = Scorer(self.spec, 1)
        self._obs = self.world.observe(sim)
        self._info, self._reward, self.t = None, 0.0, 0

    def before_step(self, action, physics: Physics) -> None:
        cmd = np.asarray(action, dtype=np.float64).reshape(1, self.spec.n_predators, 2)
        self._start = iteration.begin(self.world, physics.sim(), cmd, self.prey.act(self._obs, self.t))

    def after_step(self, physics: Physics) -> None:
        sim = physics.sim()
        s = self.spec
        self._info = iteration.finish(self.world, sim, self._start, s.rule, s.k, s.capture_eps)
        self._reward = float(self._scorer.update(self.t, self._info.captured, self._info.moved,
                                                  self._info.proximity).mean())
        self._obs = self.world.observe(sim)
        self.t += 1

    def action_spec(self, physics):
        return specs.BoundedArray((self.spec.n_predators, 2), np.float64, -1.0, 1.0, name="wheels")

    def observation_spec(self, physics):
        n, r, m = self.spec.n_predators, self.spec.world.n_robots, self.spec.n_prey
        return collections.OrderedDict(
            ir=specs.BoundedArray((n, 8), np.float64, 0.0, 1.0, name="ir"),
            light=specs.BoundedArray((n, 8), np.float64, 0.0, 1.0, name="light"),
            state=specs.Array((r, 6), np.float64, name="state"),
            captured=specs.BoundedArray((m,), np.float64, 0.0, 1.0, name="captured"),
        )

    def get_observation(self, physics):
        o = self._obs
        caught = np.zeros(self.spec.n_prey) if self._info is None else self._info.captured[0].astype(float)
        return collections.OrderedDict(
            ir=o.predator_ir[0].copy(), light=o.light[0].copy(),
            state=np.concatenate([o.pose[0], o.velocity[0]], axis=-1), captured=caught,
        )

    def get_reward(self, physics) -> float:
        return self._reward

    def get_termination(self, physics):
        if self._scorer is not None and self._scorer.done[0]:
            # capture ends validation tasks 1-2 (terminal); the epoch's end is a time limit
            return 0.0 if self._scorer.capture_time[0] >= 0 and self.t < self.spec.iterations else 1.0
        return None

    def reward_spec(self):
        return specs.BoundedArray((), np.float64, self.spec.min_reward, self.spec.max_reward, name="reward")


def as_observation(obs: dict, n_predators: int) -> Observation:
    """A batch-of-one world Observation from an environment observation (prey IR zeroed),
    so the batched controllers can drive the environment."""
    state = np.asarray(obs["state"])[None]
    ir = np.zeros(state.shape[:2] + (8,))
    ir[:, :n_predators] = obs["ir"]
    return Observation(ir=ir, light=np.asarray(obs["light"])[None], pose=state[..., :3],
                       velocity=state[..., 3:], n_predators=n_predators)


def load(task: str, *, team_type: int | None = None, task_id: int | None = None, seed: int | None = None,
         prey=None, **overrides) -> control.Environment:
    """A dm_control environment, e.g. load("pursuit", team_type=2, seed=0), load("validation", task_id=3).

    overrides: world and task settings (arena_side, iterations, idle_exclusion, ...).
    prey: "evolved" (default when shipped), "braitenberg", an .npz path or a policy.
    """
    spec = get_task(task, team_type=team_type, task_id=task_id, **overrides)
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise ValueError(f"seed={seed!r} is not allowed: it must be a non-negative integer or None")
    if seed is None:
        seed = int(np.random.SeedSequence().generate_state(1, np.uint32)[0])
    world = World(spec.world)
    physics = Physics.from_model(mj_core.MjModel(world.model))
    env_task = PursuitTask(spec, world, make_prey(prey), seed)
    return control.Environment(physics, env_task, time_limit=float("inf"),
                               n_sub_steps=spec.world.n_substeps, legacy_step=False)
