"""A config's method and its parameters, checked before anything is allocated: the method's name, the
parameters given (protocol.method_params, then method.params, which win), the population size
(method.population_size, else the method's share of the budget at protocol.population_scale), the memory these
sizes need on this machine and the controller's genes. The method's Params are built once, here, and the run's
Method is made from them."""

from __future__ import annotations

import dataclasses

from cone_mj.core import checks, memory
from cone_mj.core.checks import CheckError, one_line
from cone_mj.core.layout import CONTROLLER_GENES, N_HIDDEN, NEURON_GENES
from cone_mj.core.memory import TOO_LARGE, size_text
from cone_mj.resolve.config_error import ConfigError, check

GENOTYPE_COPIES = (
    4  # parents, offspring, their fitness rows and the operators' scratch: float64 copies per gene
)
EPOCH_BYTES = 256  # one evaluation's epoch: its seeds, fitness, capture and label rows (float64 and int64)
SET_ELSEWHERE = {"n_predators": "task", "population_size": "method.population_size"}  # not a given parameter


def method_params(data: dict, task) -> tuple[dict, object]:
    """The method's parameters for this task (n_predators, population_size, the given ones) and its Params,
    built once from them and checked: by the Params, for the memory they need and the controller's genes;
    ConfigError under the key that set a bad value."""
    from cone_mj.evo.params import BudgetShare
    from cone_mj.evo.registry import get as get_method
    from cone_mj.evo.registry import make_params, method_names

    m, p = data["method"], data["protocol"]
    name, size = m["name"], m["population_size"]
    check("method.name", checks.choice, name, method_names())
    check(
        "method.population_size",
        checks.integer,
        size,
        1,
        null="the paper default x protocol.population_scale",
    )
    entry = get_method(name)
    params = {**dict(p["method_params"]), **dict(m["params"])}  # each with the key that set it
    keys = {k: f"{'method.params' if k in m['params'] else 'protocol.method_params'}.{k}" for k in params}
    fields = sorted(f.name for f in dataclasses.fields(entry.Params))
    for key in params:
        if key in SET_ELSEWHERE:
            raise ConfigError(f"{keys[key]} is not allowed: it is set by {SET_ELSEWHERE[key]}")
        if key in entry.Params.refused:
            raise ConfigError(f"{keys[key]} is not allowed for {name}: {entry.Params.refused[key]}")
        if key not in fields:
            allowed = ", ".join(f for f in fields if f not in SET_ELSEWHERE)
            raise ConfigError(f"{keys[key]} is not a parameter of {name}: allowed are {allowed}")
    size_key = "protocol.population_scale" if size is None else "method.population_size"
    try:
        built = make_params(
            name,
            n_predators=task.n_predators,
            **params,
            population_size=BudgetShare(p["population_scale"]) if size is None else size,
        )
        # no arrays yet: the populations' genes and a generation's epochs, against this machine's memory
        populations = built.n_predators * built.population_size * built.genotype_genes * 8 * GENOTYPE_COPIES
        epochs = built.evaluations_per_generation * p["n_epochs"] * EPOCH_BYTES
        larger = (
            (size_key, built.population_size)
            if populations >= epochs
            else ("protocol.n_epochs", p["n_epochs"])
        )
        parts = f"{size_text(populations)} for the populations, {size_text(epochs)} for a generation's epochs"
        memory.check_fits(*larger, populations + epochs, "the run", parts)
    except (ValueError, TypeError) as e:
        if isinstance(e, CheckError) and e.reason == TOO_LARGE:
            raise ConfigError(str(e)) from None
        if isinstance(e, CheckError) and e.name in params:
            raise ConfigError(f"method {name}: {e.renamed(keys[e.name])}") from None
        raise ConfigError(f"method {name}: {one_line(e)}") from None
    if built.controller_genes != CONTROLLER_GENES:
        layout = ", ".join(f"{keys[k]}={params[k]}" for k in ("hidden_units", "neuron_genes") if k in params)
        raise ConfigError(
            f"method {name}: {layout} is not allowed: the predator network is {CONTROLLER_GENES} genes "
            f"({N_HIDDEN} hidden units x {NEURON_GENES}, docs/interfaces.md)"
        )
    return {"n_predators": task.n_predators, "population_size": built.population_size, **params}, built
