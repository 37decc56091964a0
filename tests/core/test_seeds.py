"""core/seeds.py, the one home of the random streams, gives the numbers their earlier homes gave
(evo/seeds.py, world/world.py, rundir/heldout.py, analysis/baselines.py, prey_evolution.py): pinned here,
taken before the move."""

import numpy as np

from cone_mj.core import seeds


def _draws(rng: np.random.Generator) -> list[int]:
    return rng.integers(0, 2**63, 3).tolist()


def test_every_stream_gives_the_numbers_it_gave_before_the_move():
    assert _draws(seeds.method_rng(7)) == [7358952113278703048, 489704638155149695, 5454251360465734535]
    assert seeds.evaluation_seeds(7, 3, 1, 3).tolist() == [
        8939821186886584533,
        12819197190519698442,
        9829368802986078301,
    ]
    assert seeds.validation_seeds(7, 3).tolist() == [
        17559002276220262541,
        3147876876828449332,
        16186442590910715187,
    ]
    assert seeds.heldout_seeds(7, 3).tolist() == [
        17096530362330692315,
        3360718389147365906,
        8252970437904389354,
    ]
    placement, noise = seeds.epoch_streams(12345678901234567890, 4)
    assert _draws(placement) == [39161558366734085, 4373361414170875315, 1343477096666917162]
    assert int(noise) == 13009637140725634262 and noise.dtype == np.uint64
    assert seeds.prey_noise_seeds([noise]).tolist() == [13009637140725647931]
    assert _draws(seeds.random_teams_rng(7)) == [
        7890931414211646363,
        7253973282902935055,
        3396271999991347421,
    ]
    assert seeds.salted_seeds(7, seeds.PREY_SELECT_SALT, 3).tolist() == [
        12470296816054872495,
        11608121310145481819,
        8177777783322168914,
    ]
    assert seeds.salted_seeds(7, seeds.PREY_TEST_SALT, 3).tolist() == [
        17985034368154723851,
        3287166529473468499,
        6242594834022886633,
    ]


def test_the_callers_use_the_one_home():
    from cone_mj.core.seeds import TEST_LIFETIMES, heldout_seeds

    np.testing.assert_array_equal(heldout_seeds(3), seeds.heldout_seeds(3, TEST_LIFETIMES))
    assert seeds.evaluation_seeds(1, 0, 0, 0).shape == (0,) and 0 <= seeds.fresh_seed() < 2**32


def test_a_generator_state_round_trips_through_json():
    rng = seeds.method_rng(5)
    rng.normal(size=7)
    again = seeds.rng_from_json(seeds.rng_to_json(rng))
    assert _draws(again) == _draws(rng)
