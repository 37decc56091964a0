"""Every random stream of cone_mj, derived from a seed with SeedSequence: the one list of spawn keys and
salts.

Under a run seed, the method's Generator, the evaluations, the validation lifetimes, the held-out test and the
baselines' random teams have spawn keys of their own, so results do not depend on batching or on how many
workers evaluate. An evaluation seed gives each epoch a sequence: start positions and a controller noise seed
(the prey's is that ^ PREY_SALT). Generator states go to JSON exactly (no pickle).
"""

from __future__ import annotations

import json

import numpy as np

# spawn keys under the run seed (apart from each other)
METHOD_KEY, EVAL_KEY, VALIDATION_KEY = 0, 1, 2  # the method's Generator, the evaluations, validation
HELDOUT_KEY = 0x7E57  # the held-out test (summary.json) and every replay of the best team
TEST_LIFETIMES = 10  # held-out lifetimes on which summary.json reports the best team
RANDOM_TEAMS_KEY = 0xBA5E  # the baselines' random teams
NOISE_KEY = 1  # under an epoch's sequence: the controller noise seed
PREY_SALT = np.uint64(0x5EED)  # the prey's noise seed is the epoch's controller noise seed ^ this
PREY_SELECT_SALT, PREY_TEST_SALT = 2**30, 2**31  # prey evolution: entropy [seed, salt] of its two seed lists


def method_rng(seed: int) -> np.random.Generator:
    """The Generator a method draws everything from, derived from the run seed."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(METHOD_KEY,))))


def evaluation_seeds(seed: int, generation: int, phase: int, n: int) -> np.ndarray:
    """The uint64 seeds of the `n` evaluations of one phase of one generation (SeedSequence-derived).

    Args:
        seed: the run's seed.
        generation: the generation.
        phase: the evaluation phase of the generation (0: the first batch).
        n: the number of evaluations.

    Returns:
        The (n,) uint64 seeds, each an evaluation's start positions and noise.
    """
    ss = np.random.SeedSequence(seed, spawn_key=(EVAL_KEY, int(generation), int(phase)))
    return ss.generate_state(n, dtype=np.uint64) if n else np.zeros(0, dtype=np.uint64)


def validation_seeds(seed: int, n: int) -> np.ndarray:
    """uint64 seeds of the `n` validation lifetimes on which every generation's candidate team is scored:
    the same in every generation, apart from every evolution seed (and from the runner's held-out test)."""
    ss = np.random.SeedSequence(seed, spawn_key=(VALIDATION_KEY,))
    return ss.generate_state(n, dtype=np.uint64) if n else np.zeros(0, dtype=np.uint64)


def heldout_seeds(seed: int, n: int = TEST_LIFETIMES) -> np.ndarray:
    """Evaluation seeds of the held-out test, from the run seed, apart from every evolution seed."""
    return np.random.SeedSequence(entropy=int(seed), spawn_key=(HELDOUT_KEY,)).generate_state(n, np.uint64)


def random_teams_rng(seed: int) -> np.random.Generator:
    """The Generator of the baselines' random teams, from the run seed's own stream."""
    return np.random.default_rng(np.random.SeedSequence(entropy=int(seed), spawn_key=(RANDOM_TEAMS_KEY,)))


def epoch_seed_sequence(seed: int, epoch: int) -> np.random.SeedSequence:
    """The seed sequence of epoch `epoch` of the evaluation (or episode stream) `seed`."""
    return np.random.SeedSequence(entropy=int(seed), spawn_key=(int(epoch),))


def epoch_streams(seed: int, epoch: int) -> tuple[np.random.Generator, np.uint64]:
    """Start-position generator and controller noise seed of one epoch."""
    ss = epoch_seed_sequence(seed, epoch)
    placement = np.random.Generator(np.random.PCG64(ss))
    noise = np.random.SeedSequence(ss.entropy, spawn_key=ss.spawn_key + (NOISE_KEY,)).generate_state(
        1, np.uint64
    )
    return placement, noise[0]


def prey_noise_seeds(noise_seeds: np.ndarray) -> np.ndarray:
    """The prey's noise seeds of epochs whose controller noise seeds are `noise_seeds`."""
    return np.asarray(noise_seeds, dtype=np.uint64) ^ PREY_SALT


def salted_seeds(seed: int, salt: int, n: int) -> np.ndarray:
    """`n` uint64 seeds from entropy [seed, salt] (prey evolution's selection and test lifetimes)."""
    return np.random.SeedSequence([seed, salt]).generate_state(n, np.uint64)


def fresh_seed() -> int:
    """A seed from the OS's entropy (uint32), for an environment made without one."""
    return int(np.random.SeedSequence().generate_state(1, np.uint32)[0])


def rng_to_json(rng: np.random.Generator) -> str:
    """A Generator's exact state as JSON text (no pickle)."""
    return json.dumps(rng.bit_generator.state)


def rng_from_json(text: str) -> np.random.Generator:
    """The Generator whose state `rng_to_json` wrote."""
    state = json.loads(text)
    bit_generator = getattr(np.random, state["bit_generator"])()
    bit_generator.state = state
    return np.random.Generator(bit_generator)
