"""The dm_control face of the world: `cone_mj.load(task, ...) -> control.Environment`.

One episode = one epoch. The agent commands the predators' wheels; the prey
policy is part of the environment. Placement, sensors, capture and scoring
are the very functions the fast evaluator runs.
"""

from __future__ import annotations

import collections
import warnings

import mujoco
import numpy as np
from dm_env import specs

from cone_mj.control.prey import make_prey
from cone_mj.core import checks
from cone_mj.core.gl import ensure_backend, is_gl_error, render_error
from cone_mj.core.layout import N_IR
from cone_mj.core.seeds import epoch_streams, fresh_seed, prey_noise_seeds
from cone_mj.env.actions import as_wheels
from cone_mj.env.observation import observation_arrays, observation_specs, state_bound
from cone_mj.env.readings import Readings
from cone_mj.tasks.fitness import Scorer
from cone_mj.tasks.registry import get_task
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world import iteration
from cone_mj.world.sim import DataSim
from cone_mj.world.world import Observation, World

# dm_control's import runs glfw.init(), which warns without a display; cone_mj's first render chooses the
# backend (core/gl.py), so that warning says nothing here. Only the warning is silenced, nothing is set.
with warnings.catch_warnings():
    warnings.filterwarnings("ignore", module="glfw")
    from dm_control.mujoco import engine
    from dm_control.mujoco.wrapper import core as mj_core
    from dm_control.rl import control


class Physics(engine.Physics):
    """MuJoCo physics stepped with plain mj_step, exactly as mujoco.batch steps it."""

    legacy_step = False

    def after_reset(self):
        mujoco.mj_forward(self.model.ptr, self.data.ptr)

    def sim(self) -> DataSim:
        return DataSim(self.model.ptr, self.data.ptr)

    def render(self, height: int = 240, width: int = 320, *args, **kwargs):
        """dm_control's render; the offscreen buffer (1024 px in the model) grows to any size asked for.

        The first render of the process chooses and loads the OpenGL backend (cone_mj.core.gl)."""
        ensure_backend()
        vis = self.model.vis.global_
        if width > vis.offwidth or height > vis.offheight:
            vis.offwidth, vis.offheight = max(width, vis.offwidth), max(height, vis.offheight)
            with self._contexts_lock:
                if self._contexts:
                    self._free_rendering_contexts()
        try:
            return super().render(height, width, *args, **kwargs)
        except Exception as e:
            if is_gl_error(e):
                raise render_error(e) from None
            raise


class PursuitTask(control.Task):
    """Predators against the environment's prey for one epoch per episode.

    Episode k of an environment made with seed s is epoch k of evaluation
    seed s in the fast evaluator, so both give the same trajectory.
    """

    def __init__(self, spec: TaskSpec, world: World, prey, seed: int):
        self.spec, self.world, self.prey = spec, world, prey
        self.reseed(seed)
        self._scorer = self._start = self._info = self._seen = None
        self._readings = Readings()
        self._reward, self.t = 0.0, 0
        self._state_high = state_bound(spec)

    def observe(self, physics: Physics) -> Observation:
        """The world's observation of `physics`' current qpos and qvel, however they were set (computed once a
        state)."""
        d = physics.data
        key = np.concatenate([d.qpos, d.qvel, d.sensordata])
        if self._seen is None or not np.array_equal(self._seen[0], key):
            self._readings.refresh(physics)
            self._seen = (np.concatenate([d.qpos, d.qvel, d.sensordata]), self.world.observe(physics.sim()))
        return self._seen[1]

    def touching(self, physics: Physics) -> np.ndarray:
        """Predator-prey shell contacts (n_predators, n_prey) at `physics`' current qpos, as capture reads
        them."""
        self._readings.refresh(physics)
        return self.world.touching(physics.sim())[0]

    def reseed(self, seed: int) -> None:
        """Restart the episode stream: the next episode is epoch 0 of evaluation seed `seed`."""
        self.seed, self.episode = checks.seed("seed", seed), -1

    @property
    def random(self):
        """dm_control's task RNG; setting one (as shimmy's reset(seed=) does) reseeds the episode stream from
        it."""
        return getattr(self, "_random_state", None)

    @random.setter
    def random(self, value) -> None:
        if isinstance(value, np.random.RandomState):
            seed = int(value.randint(0, 2**32, dtype=np.uint64))
        elif isinstance(value, np.random.Generator):
            seed = int(value.integers(0, 2**63))
        else:
            raise ValueError(
                f"random={value!r} is not allowed: use a numpy RandomState or Generator (or reseed(seed))"
            )
        self._random_state = value
        self.reseed(seed)

    _random = random  # the attribute shimmy's DmControlCompatibilityV0 sets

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
        self._readings.mark(physics.data)  # place sensed the start state
        self.prey.reset(prey_noise_seeds([noise_seed]))
        self._scorer = Scorer(self.spec, 1)
        self._info, self._reward, self.t = None, 0.0, 0

    def before_step(self, action, physics: Physics) -> None:
        cmd = check_action(action, self.spec.n_predators)[None]
        sim = physics.sim()
        self._start = iteration.begin(self.world, sim, cmd, self.prey.act(self.observe(physics), self.t))

    def after_step(self, physics: Physics) -> None:
        sim = physics.sim()
        s = self.spec
        self._info = iteration.finish(self.world, sim, self._start, s.rule, s.k, s.capture_eps)
        self._readings.mark(physics.data)  # finish sensed the state the step reached
        self._reward = float(
            self._scorer.update(self.t, self._info.captured, self._info.moved, self._info.proximity).mean()
        )
        self.t += 1

    def action_spec(self, physics):
        return specs.BoundedArray((self.spec.n_predators, 2), np.float64, -1.0, 1.0, name="wheels")

    def observation_spec(self, physics):
        return observation_specs(self.spec)

    def get_observation(self, physics):
        """The sensors and state of `physics` as it is now; `captured` is the last iteration's capture
        decision."""
        o = self.observe(physics)
        caught = np.zeros((1, self.spec.n_prey)) if self._info is None else self._info.captured.astype(float)
        return collections.OrderedDict(
            (k, v[0]) for k, v in observation_arrays(o, caught, self._state_high).items()
        )

    def get_reward(self, physics) -> float:
        return self._reward

    def get_termination(self, physics):
        if self._scorer is not None and self._scorer.done[0]:
            terminated, _ = self._scorer.endings(self.t)
            return 0.0 if terminated[0] else 1.0
        return None

    def reward_spec(self):
        return specs.BoundedArray((), np.float64, self.spec.min_reward, self.spec.max_reward, name="reward")


class PursuitEnvironment(control.Environment):
    """control.Environment whose reward_spec is the task's bounded one (dm_control's default is unbounded)."""

    def reward_spec(self):
        return self.task.reward_spec()


def check_action(action, n_predators: int) -> np.ndarray:
    """Wheel commands (n_predators, 2) as float64; another dtype, shape or a non-finite value is refused (one
    line).

    Values outside [-1, 1] are clipped (as MuJoCo clamps a limited actuator), not refused.
    """
    return as_wheels(action, (n_predators, 2))


def as_observation(obs: dict, n_predators: int) -> Observation:
    """A world Observation from an environment observation (prey IR zeroed), so the batched controllers can
    drive the environment: a batch of one, or of N from the vector env's observation (leading axis N)."""
    batched = np.ndim(obs["state"]) == 3
    state = np.asarray(obs["state"]) if batched else np.asarray(obs["state"])[None]
    ir = np.zeros(state.shape[:2] + (N_IR,))
    ir[:, :n_predators] = obs["ir"]
    light = np.asarray(obs["light"]) if batched else np.asarray(obs["light"])[None]
    return Observation(
        ir=ir, light=light, pose=state[..., :3], velocity=state[..., 3:], n_predators=n_predators
    )


def load(task: str, *, seed: int | None = None, prey=None, **overrides) -> control.Environment:
    """A dm_control environment, e.g. load("pursuit", team_type=2, seed=0), load("validation", task_id=3).

    overrides: the task family's selector (team_type, task_id, an entry point family's own; its default when
    not given) and world and task settings (arena_side, iterations, idle_exclusion, ...).
    prey: "evolved" (default when shipped), "braitenberg", an .npz path or a policy.
    """
    spec = get_task(task, **overrides)
    seed = fresh_seed() if seed is None else checks.seed("seed", seed)
    world = World(spec.world)
    physics = Physics.from_model(mj_core.MjModel(world.model))
    env_task = PursuitTask(spec, world, make_prey(prey), seed)
    return PursuitEnvironment(
        physics, env_task, time_limit=float("inf"), n_sub_steps=spec.world.n_substeps, legacy_step=False
    )
