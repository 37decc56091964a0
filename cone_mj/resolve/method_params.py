"""A config's method and its parameters, checked before anything is allocated: the names given
(protocol.method_params, then method.params), the population size (method.population_size, else the method's
share of the budget at protocol.population_scale), the memory these sizes need on this machine and the
controller's genes. The method's Params are built once, here, and the run's Method is made from them."""

from __future__ import annotations

import dataclasses

from cone_mj.core import checks
from cone_mj.core.checks import CheckError, one_line
from cone_mj.core.layout import CONTROLLER_GENES, N_HIDDEN, NEURON_GENES
from cone_mj.core.memory import available_bytes, size_text
from cone_mj.resolve.config_error import ConfigError, check

GENOTYPE_COPIES = (
    4  # parents, offspring, their fitness rows and the operators' scratch: float64 copies per gene
)
EPOCH_BYTES = 256  # one evaluation's epoch: its seeds, fitness, capture and label rows (float64 and int64)
SET_ELSEWHERE = {"n_predators": "task", "population_size": "method.population_size"}  # not a given parameter


def check_fits(params, n_epochs: int, population_key: str, available: int | None = None) -> None:
    """CheckError when a method's populations (`params`: its Params) or a generation's epochs need more memory
    than is available; `population_key` is the config key that set the population size."""
    available = available_bytes() if available is None else available
    genes = params.n_predators * params.population_size * params.genotype_genes
    populations = genes * 8 * GENOTYPE_COPIES
    epochs = params.evaluations_per_generation * n_epochs * EPOCH_BYTES
    if populations + epochs <= available:
        return
    key, value = (
        (population_key, params.population_size) if populations >= epochs else ("protocol.n_epochs", n_epochs)
    )
    raise CheckError(
        key,
        value,
        "too large for this machine",
        f"{key}={value} is not allowed: the run would need about {size_text(populations + epochs)} of memory "
        f"({size_text(populations)} for the populations, {size_text(epochs)} for a generation's epochs) and "
        f"{size_text(available)} is available",
    )


def given_params(data: dict) -> tuple[dict, dict]:
    """The method's parameters (protocol.method_params, then method.params, which win) and the key that set each."""
    m, p = data["method"], data["protocol"]
    params = {**dict(p["method_params"]), **dict(m["params"])}
    keys = {k: f"{'method.params' if k in m['params'] else 'protocol.method_params'}.{k}" for k in params}
    return params, keys


def _check_names(name: str, entry, params: dict, keys: dict) -> None:
    """Every given parameter is one of the method's own (not set by another key, not refused by this method)."""
    names = sorted(f.name for f in dataclasses.fields(entry.Params))
    for key in params:
        if key in SET_ELSEWHERE:
            raise ConfigError(f"{keys[key]} is not allowed: it is set by {SET_ELSEWHERE[key]}")
        if key in entry.Params.refused:
            raise ConfigError(f"{keys[key]} is not allowed for {name}: {entry.Params.refused[key]}")
        if key not in names:
            allowed = ", ".join(f for f in names if f not in SET_ELSEWHERE)
            raise ConfigError(f"{keys[key]} is not a parameter of {name}: allowed are {allowed}")


def method_params(data: dict, task) -> tuple[dict, object]:
    """The method's parameters for this task (n_predators, population_size, the given ones) and its Params, built
    once from them: checked by the Params, for the memory they need and the controller's genes; ConfigError under
    the key that set a bad value."""
    from cone_mj.evo.params import BudgetShare
    from cone_mj.evo.registry import get as get_method
    from cone_mj.evo.registry import make_params, method_names

    m, p = data["method"], data["protocol"]
    check("method.name", checks.choice, m["name"], method_names())
    entry = get_method(m["name"])
    default_size = "the paper default x protocol.population_scale"
    check("method.population_size", checks.integer, m["population_size"], 1, null=default_size)
    params, keys = given_params(data)
    _check_names(m["name"], entry, params, keys)
    given_size = m["population_size"] is not None
    size = m["population_size"] if given_size else BudgetShare(p["population_scale"])
    try:
        built = make_params(m["name"], n_predators=task.n_predators, population_size=size, **params)
        check_fits(
            built, p["n_epochs"], "method.population_size" if given_size else "protocol.population_scale"
        )
    except (ValueError, TypeError) as e:
        if isinstance(e, CheckError) and e.reason == "too large for this machine":
            raise ConfigError(str(e)) from None
        if isinstance(e, CheckError) and e.name in params:
            raise ConfigError(f"method {m['name']}: {e.renamed(keys[e.name])}") from None
        raise ConfigError(f"method {m['name']}: {one_line(e)}") from None
    if built.controller_genes != CONTROLLER_GENES:
        layout = ", ".join(f"{keys[k]}={params[k]}" for k in ("hidden_units", "neuron_genes") if k in params)
        raise ConfigError(
            f"method {m['name']}: {layout} is not allowed: the predator network is {CONTROLLER_GENES} genes "
            f"({N_HIDDEN} hidden units x {NEURON_GENES}, docs/interfaces.md)"
        )
    return {"n_predators": task.n_predators, "population_size": built.population_size, **params}, built
