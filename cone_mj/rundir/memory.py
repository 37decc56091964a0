"""Memory a run's sizes need, estimated before anything is allocated: a population or an epoch count that
cannot fit is one line naming its key (a MemoryError and a half-made run directory otherwise)."""

from __future__ import annotations

from cone_mj.core.checks import CheckError
from cone_mj.core.memory import available_bytes, size_text

GENOTYPE_COPIES = 4  # parents, offspring, their fitness rows and the operators' scratch: float64 copies per gene
EPOCH_BYTES = 256  # one evaluation's epoch: its seeds, fitness, capture and label rows (float64 and int64)


def check_fits(params, n_epochs: int, population_key: str, available: int | None = None) -> None:
    """CheckError when a method's populations (`params`: its Params) or a generation's epochs need more memory
    than is available; `population_key` is the config key that set the population size."""
    available = available_bytes() if available is None else available
    genes = params.n_predators * params.population_size * params.genotype_genes
    populations = genes * 8 * GENOTYPE_COPIES
    epochs = params.evaluations_per_generation * n_epochs * EPOCH_BYTES
    if populations + epochs <= available:
        return
    key, value = (population_key, params.population_size) if populations >= epochs else ("protocol.n_epochs", n_epochs)
    raise CheckError(key, value, "too large for this machine",
                     f"{key}={value} is not allowed: the run would need about {size_text(populations + epochs)} of memory "
                     f"({size_text(populations)} for the populations, {size_text(epochs)} for a generation's epochs) and "
                     f"{size_text(available)} is available")  # fmt: skip
