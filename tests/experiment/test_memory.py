"""Sizes are checked against the memory they need before anything is allocated (issue 20: a MemoryError and a
half-made run directory before)."""

import pytest

from cone_mj.core.checks import CheckError
from cone_mj.core.memory import available_bytes
from cone_mj.evo.registry import get
from cone_mj.resolve.method_params import check_fits

from .helpers import cli


@pytest.mark.parametrize(("override", "key", "why"), [
    ("method.population_size=100000000", "method.population_size", "the run would need about"),
    ("protocol.n_epochs=1000000000", "protocol.n_epochs", "it must be an integer in 1-10000"),  # the bound first
    # within the bound, the estimate names the larger part: the epochs
    ("method.population_size=5000000 protocol.n_epochs=10000", "protocol.n_epochs", "the run would need about"),
])  # fmt: skip
def test_a_size_beyond_memory_is_one_line_and_writes_nothing(override, key, why, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *override.split(), "workers=0", "render=false")
    assert code == 2 and err.count("\n") == 1, err
    assert f"{key}=" in err and f"is not allowed: {why}" in err, err
    assert not (tmp_path / "runs").exists()


def test_the_estimate_names_the_larger_part_and_passes_what_fits():
    params = get("cne").Params(n_predators=3, population_size=146)
    check_fits(params, 10, "method.population_size", available=10**9)  # the paper's sizes fit in 1 GB
    with pytest.raises(CheckError, match=r"^protocol\.n_epochs=1000 is not allowed"):  # 37 MB of epochs, 2 MB of genes
        check_fits(params, 1000, "method.population_size", available=10**7)
    big = get("cne").Params(n_predators=3, population_size=10**6)
    with pytest.raises(CheckError, match=r"^protocol\.population_scale=1000000 is not allowed"):
        check_fits(big, 1, "protocol.population_scale", available=10**9)
    assert available_bytes() > 0
