"""Bad input fails early with one clear line naming the bad value and what is allowed."""

import numpy as np
import pytest

from cone_mj.evaluate.synthetic import SyntheticTeamEvaluator
from cone_mj.evo import CCGA, CONE, MESP, default_population_size, make_method, train
from cone_mj.evo.operators import burst_mutate
from cone_mj.evo.specialization import check_bst, is_specialized


def _one_line(excinfo):
    assert "\n" not in str(excinfo.value)
    return str(excinfo.value)


def test_unknown_method():
    with pytest.raises(ValueError) as e:
        make_method("nes", n_predators=2)
    msg = _one_line(e)
    assert "'nes'" in msg and "cne, ccga, mesp, cone" in msg
    with pytest.raises(ValueError, match="unknown method 'gp'"):
        default_population_size("gp", 2)


def test_population_smaller_than_the_elite():
    with pytest.raises(ValueError) as e:
        CCGA(n_predators=2, population_size=3)
    assert "population_size=3 is smaller than the elite" in _one_line(e) and ">= 4" in str(e.value)
    with pytest.raises(ValueError) as e:
        MESP(n_predators=2, population_size=18)  # sub-populations of 3: no elite at 25 %
    assert "sub-populations of 3" in _one_line(e) and "population_size >= 24" in str(e.value)
    MESP(n_predators=2, population_size=24)  # sub-populations of 4: elite of 1


def test_gene_range_inverted():
    with pytest.raises(ValueError) as e:
        CONE(n_predators=2, gene_low=10.0, gene_high=-10.0)
    assert "gene range inverted: gene_low=10.0 must be < gene_high=-10.0" == _one_line(e)
    with pytest.raises(ValueError, match="init range"):
        CONE(n_predators=2, init_low=0.0, init_high=20.0)


@pytest.mark.parametrize("bst", [1.5, -0.1, float("nan")])
def test_bst_outside_unit_interval(bst):
    with pytest.raises(ValueError) as e:
        CONE(n_predators=2, bst=bst)
    assert f"bst={bst!r}" in _one_line(e) and "[0, 1]" in str(e.value)
    with pytest.raises(ValueError):
        check_bst(bst)
    with pytest.raises(ValueError):
        is_specialized(0.2, bst)


@pytest.mark.parametrize(
    "kw, needle",
    [
        ({"elite_fraction": 0.0}, "elite_fraction=0.0"),
        ({"elite_fraction": 1.5}, "elite_fraction=1.5"),
        ({"mutation_p": 1.2}, "mutation_p=1.2"),
        ({"mutation_scale": 0.0}, "mutation_scale=0.0"),
        ({"mutation_beyond": "bounce"}, "mutation_beyond='bounce'"),
        ({"n_predators": 0}, "n_predators=0"),
        ({"population_size": 2.5}, "population_size=2.5"),
        ({"gst_window": 0}, "gst_window=0"),
        ({"initial_gst": 1.2}, "initial_gst=1.2"),
        ({"use_gdm": "no"}, "use_gdm='no'"),
    ],
)
def test_other_bad_parameters(kw, needle):
    with pytest.raises(ValueError) as e:
        CONE(**{"n_predators": 2, **kw})
    assert needle in _one_line(e)


def test_bad_operator_arguments():
    with pytest.raises(ValueError, match="beyond='wrap'"):
        burst_mutate(np.random.default_rng(0), np.zeros(4), p=1.0, beyond="wrap")


def test_ablation_flags_cannot_be_overridden():
    with pytest.raises(ValueError, match="cone-1 fixes use_gdm"):
        make_method("cone-1", n_predators=2, use_gdm=True)


def test_trainer_checks_team_size_and_generations():
    with pytest.raises(ValueError, match="n_predators=3 but the method was built for n_predators=2"):
        train(make_method("mesp", n_predators=2), SyntheticTeamEvaluator(n_predators=3), 1)
    with pytest.raises(ValueError, match="generations=-1"):
        train(make_method("mesp", n_predators=2), SyntheticTeamEvaluator(n_predators=2), -1)


def test_state_of_another_method_is_rejected():
    state = make_method("mesp", n_predators=2).state_dict()
    with pytest.raises(ValueError, match="'mesp' cannot be loaded into 'cone'"):
        make_method("cone", n_predators=2).load_state_dict(state)
    other = make_method("cone", n_predators=2, population_size=48).state_dict()
    with pytest.raises(ValueError, match="different parameters: population_size"):
        make_method("cone", n_predators=2).load_state_dict(other)
