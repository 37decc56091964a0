"""The dm_control Task of the world: one epoch per episode, the very functions the fast evaluator runs.

Episode k of an environment made with seed s is epoch k of evaluation seed s in the fast evaluator
(placement, sensors, capture and scoring alike), so both give the same trajectory.
"""

from __future__ import annotations

import collections

import numpy as np
from dm_control.rl import control
from dm_env import specs

from cone_mj.core import checks
from cone_mj.core.seeds import epoch_streams, prey_noise_seeds
from cone_mj.env.actions import check_action
from cone_mj.env.observation import observation_arrays, observation_specs, state_bound
from cone_mj.env.physics import Physics
from cone_mj.env.readings import Readings
from cone_mj.tasks.fitness import Scorer
from cone_mj.tasks.spec import TaskSpec
from cone_mj.world import iteration
from cone_mj.world.world import Observation, World


class PursuitTask(control.Task):
    """Predators against the environment's prey for one epoch per episode.

    Args:
        spec: the task (team type or validation task, world and capture settings).
        world: the world built from the task's world settings.
        prey (Any): the prey policy (control.prey.make_prey's).
        seed: the evaluation seed of the episode stream (episode k is its epoch k).

    Raises:
        ValueError: a seed that is not an integer in [0, 2**64) (one line).
    """

    def __init__(self, spec: TaskSpec, world: World, prey, seed: int):
        self.spec, self.world, self.prey = spec, world, prey
        self.reseed(seed)
        self._scorer = self._start = self._info = self._seen = None
        self._readings = Readings()
        self._reward, self.t = 0.0, 0
        self._state_high = state_bound(spec)

    def observe(self, physics: Physics) -> Observation:
        """The world's observation of `physics`' current qpos and qvel, however they were set.

        Computed once per state: a second call at the same qpos, qvel and sensor data gives it again.

        Args:
            physics: the environment's physics.

        Returns:
            The world's Observation (a batch of one).
        """
        d = physics.data
        key = np.concatenate([d.qpos, d.qvel, d.sensordata])
        if self._seen is None or not np.array_equal(self._seen[0], key):
            self._readings.refresh(physics)
            self._seen = (np.concatenate([d.qpos, d.qvel, d.sensordata]), self.world.observe(physics.sim()))
        return self._seen[1]

    def touching(self, physics: Physics) -> np.ndarray:
        """The predator-prey shell contacts at `physics`' current qpos, as capture reads them.

        Args:
            physics: the environment's physics.

        Returns:
            A (n_predators, n_prey) bool array.
        """
        self._readings.refresh(physics)
        return self.world.touching(physics.sim())[0]

    def reseed(self, seed: int) -> None:
        """Restart the episode stream: the next episode is epoch 0 of evaluation seed `seed`.

        Args:
            seed: the evaluation seed.

        Raises:
            ValueError: a seed that is not an integer in [0, 2**64) (one line).
        """
        self.seed, self.episode = checks.seed("seed", seed), -1

    @property
    def random(self):
        """dm_control's task RNG; setting one (as shimmy's reset(seed=) does) reseeds the episode stream."""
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
        """Start the next epoch: place the robots at its start positions and reset the prey and the score.

        Args:
            physics: the environment's physics.
        """
        self.episode += 1
        rng, noise_seed = epoch_streams(self.seed, self.episode)
        sim = physics.sim()
        self.world.place(sim, self.world.sample_starts(rng)[None])
        self._readings.mark(physics.data)  # place sensed the start state
        self.prey.reset(prey_noise_seeds([noise_seed]))
        self._scorer = Scorer(self.spec, 1)
        self._info, self._reward, self.t = None, 0.0, 0

    def before_step(self, action, physics: Physics) -> None:
        """Command the predators' wheels and the prey's for the iteration the environment steps next.

        Args:
            action (ArrayLike): (n_predators, 2) wheel commands in [-1, 1] (clipped beyond).
            physics: the environment's physics.

        Raises:
            ValueError: an action of another dtype or shape, or not finite (one line).
        """
        cmd = check_action(action, self.spec.n_predators)[None]
        sim = physics.sim()
        self._start = iteration.begin(self.world, sim, cmd, self.prey.act(self.observe(physics), self.t))

    def after_step(self, physics: Physics) -> None:
        """Finish the iteration: sense, decide captures and score it.

        Args:
            physics: the environment's physics.
        """
        sim = physics.sim()
        s = self.spec
        self._info = iteration.finish(self.world, sim, self._start, s.rule, s.k, s.capture_eps)
        self._readings.mark(physics.data)  # finish sensed the state the step reached
        self._reward = float(
            self._scorer.update(self.t, self._info.captured, self._info.moved, self._info.proximity).mean()
        )
        self.t += 1

    def action_spec(self, physics):
        """The action: one (left, right) wheel command in [-1, 1] per predator.

        Args:
            physics (Physics): the environment's physics.

        Returns:
            (specs.BoundedArray): the (n_predators, 2) float64 spec "wheels".
        """
        return specs.BoundedArray((self.spec.n_predators, 2), np.float64, -1.0, 1.0, name="wheels")

    def observation_spec(self, physics):
        """The observation: the predators' IR and light rings, every robot's state and the captures.

        Args:
            physics (Physics): the environment's physics.

        Returns:
            (dict[str, specs.BoundedArray]): the specs of ir, light, state and captured.
        """
        return observation_specs(self.spec)

    def get_observation(self, physics):
        """Read the sensors and state of `physics` as it is now; `captured` is the last iteration's decision.

        Args:
            physics (Physics): the environment's physics.

        Returns:
            (collections.OrderedDict): ir, light, state and captured arrays, as observation_spec gives them.
        """
        o = self.observe(physics)
        caught = np.zeros((1, self.spec.n_prey)) if self._info is None else self._info.captured.astype(float)
        return collections.OrderedDict(
            (k, v[0]) for k, v in observation_arrays(o, caught, self._state_high).items()
        )

    def get_reward(self, physics) -> float:
        """The team's reward of the last iteration (the task's fitness terms, over the prey).

        Args:
            physics (Physics): the environment's physics.

        Returns:
            The reward, within reward_spec's bounds.
        """
        return self._reward

    def get_termination(self, physics):
        """Whether the epoch ended: by a capture that ends it, or at its end.

        Args:
            physics (Physics): the environment's physics.

        Returns:
            (float | None): the discount, 0.0 after a capture that ends the epoch, 1.0 at its end; None
                while it runs.
        """
        if self._scorer is not None and self._scorer.done[0]:
            terminated, _ = self._scorer.endings(self.t)
            return 0.0 if terminated[0] else 1.0
        return None

    def reward_spec(self):
        """The reward: a float64 scalar bounded by the task's lowest and highest reward.

        Returns:
            (specs.BoundedArray): the spec "reward".
        """
        return specs.BoundedArray((), np.float64, self.spec.min_reward, self.spec.max_reward, name="reward")
