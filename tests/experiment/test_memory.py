"""Sizes are checked against the memory they need before anything is allocated (issue 20: a MemoryError and a
half-made run directory before)."""

from types import SimpleNamespace

import pytest

from cone_mj.core import memory
from cone_mj.core.memory import available_bytes
from cone_mj.resolve.config_error import ConfigError
from cone_mj.resolve.method_params import method_params

from .helpers import cli


@pytest.mark.parametrize(
    ("override", "key", "why"),
    [
        ("method.population_size=100000000", "method.population_size", "the run would need about"),
        # the bound first
        (
            "protocol.n_epochs=1000000000",
            "protocol.n_epochs",
            "it must be an integer in 1-10000",
        ),
        # within the bound, the estimate names the larger part: the epochs
        (
            "method.population_size=5000000 protocol.n_epochs=10000",
            "protocol.n_epochs",
            "the run would need about",
        ),
    ],
)
def test_a_size_beyond_memory_is_one_line_and_writes_nothing(
    override, key, why, tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *override.split(), "workers=0", "render=false")
    assert code == 2 and err.count("\n") == 1, err
    assert f"{key}=" in err and f"is not allowed: {why}" in err, err
    assert not (tmp_path / "runs").exists()


def _method_params(monkeypatch, available, size, n_epochs):
    """CNE's Params for 3 predators, checked against `available` bytes of memory."""
    monkeypatch.setattr(memory, "available_bytes", lambda: available)
    data = {
        "method": {"name": "cne", "population_size": size, "params": {}},
        "protocol": {"method_params": {}, "population_scale": 1.0, "n_epochs": n_epochs},
    }
    return method_params(data, SimpleNamespace(n_predators=3))


def test_the_estimate_names_the_larger_part_and_passes_what_fits(monkeypatch):
    assert available_bytes() > 0
    assert _method_params(monkeypatch, 10**9, 146, 10)[1].population_size == 146  # the paper's fit in 1 GB
    with pytest.raises(ConfigError, match=r"^protocol\.n_epochs=1000 is not allowed: the run would need"):
        _method_params(monkeypatch, 10**7, 146, 1000)  # 37 MB of epochs, 2 MB of genes
    with pytest.raises(ConfigError, match=r"^method\.population_size=1000000 is not allowed"):
        _method_params(monkeypatch, 10**9, 10**6, 1)
    with pytest.raises(ConfigError, match=r"^protocol\.population_scale=602 is not allowed"):  # CNE's share
        _method_params(monkeypatch, 10**5, None, 1)
