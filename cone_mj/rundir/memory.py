"""Memory a run's sizes need, estimated before anything is allocated: a population or an epoch count that
cannot fit is one line naming its key (a MemoryError and a half-made run directory otherwise)."""

from __future__ import annotations

import os

from cone_mj.core.checks import CheckError

GENOTYPE_COPIES = 4  # parents, offspring, their fitness rows and the operators' scratch: float64 copies per gene
EPOCH_BYTES = 256  # one evaluation's epoch: its seeds, fitness, capture and label rows (float64 and int64)


def available_bytes() -> int:
    """Memory this process can still take (MemAvailable on Linux; physical memory elsewhere)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def _size(n: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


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
                     f"{key}={value} is not allowed: the run would need about {_size(populations + epochs)} of memory "
                     f"({_size(populations)} for the populations, {_size(epochs)} for a generation's epochs) and "
                     f"{_size(available)} is available")  # fmt: skip
