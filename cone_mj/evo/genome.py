"""Genome layouts shared by the world and the methods (docs/interfaces.md).

A neuron genotype is 24 genes (22 input weights: 8 IR, 8 light, 6 recurrent,
then 2 output weights); a complete controller is 6 neurons = 144 genes with
neuron k at genes [24k, 24k + 24). These are the defaults; the methods take
the layout as `EvoParams.hidden_units` / `neuron_genes` (the prey's net of
Sect. 3.5.1 is 5 neurons of 10 genes: 8 IR weights then 2 output weights,
50 genes). Population sizes follow Table 3 of Nitschke, Schut & Eiben (2012).
"""

from __future__ import annotations

import numpy as np

N_IR, N_LIGHT, N_HIDDEN, N_OUTPUTS = 8, 8, 6, 2
N_INPUTS = N_IR + N_LIGHT + N_HIDDEN  # 22
NEURON_GENES = N_INPUTS + N_OUTPUTS  # 24
CONTROLLER_GENES = N_HIDDEN * NEURON_GENES  # 144
GENE_RANGE = (-10.0, 10.0)  # Table 3
INIT_RANGE = (0.0, 1.0)  # Sects. 3.3.4.1, 3.3.7.1

TOTAL_GENOTYPES = 600  # Table 3: "Total number of genotypes 600"
_MESP_SIZE = 100  # Table 3: 100 per population for MESP


def neurons_to_controller(
    neurons: np.ndarray, hidden_units: int = N_HIDDEN, neuron_genes: int = NEURON_GENES
) -> np.ndarray:
    """(..., u, L) neuron genotypes -> (..., u L) controller genomes (default u, L = 6, 24 -> 144)."""
    neurons = np.asarray(neurons)
    if neurons.shape[-2:] != (hidden_units, neuron_genes):
        raise ValueError(f"neurons must end in ({hidden_units}, {neuron_genes}), got shape {neurons.shape}")
    return neurons.reshape(neurons.shape[:-2] + (hidden_units * neuron_genes,))


def controller_to_neurons(
    genome: np.ndarray, hidden_units: int = N_HIDDEN, neuron_genes: int = NEURON_GENES
) -> np.ndarray:
    """(..., u L) controller genomes -> (..., u, L) neuron genotypes (neuron k at genes [kL, kL + L))."""
    genome = np.asarray(genome)
    if genome.shape[-1] != hidden_units * neuron_genes:
        raise ValueError(f"genome must end in {hidden_units * neuron_genes} genes, got shape {genome.shape}")
    return genome.reshape(genome.shape[:-1] + (hidden_units, neuron_genes))


def random_genomes(rng: np.random.Generator, shape: tuple[int, ...], low: float, high: float) -> np.ndarray:
    """Genes drawn U[low, high] (the paper initialises U[0, 1])."""
    return rng.uniform(low, high, size=shape)


def default_population_size(method: str, n_predators: int, hidden_units: int = N_HIDDEN) -> int:
    """Genotypes per population (Table 3 and Sect. 3.3).

    CCGA/CONE: 300/200/150/120/100 for 2..6 predators, i.e. 600 // n (600 for
    one predator as in validation task 1), at least hidden_units; MESP: 100 per
    population (600 for one predator, validation task 1); CNE: one population
    of 600 (the total).
    """
    if isinstance(n_predators, bool) or not isinstance(n_predators, (int, np.integer)) or n_predators < 1:
        raise ValueError(f"n_predators={n_predators!r} is not allowed: it must be an integer >= 1")
    name = str(method).lower()
    if name == "cne":
        return TOTAL_GENOTYPES
    if name == "mesp":
        return TOTAL_GENOTYPES if n_predators == 1 else _MESP_SIZE
    if name in ("ccga", "cone", "cone-1", "cone-2", "cone-3", "cone-4"):
        return max(TOTAL_GENOTYPES // int(n_predators), int(hidden_units))
    raise ValueError(f"unknown method {method!r}; allowed: cne, ccga, mesp, cone, cone-1..cone-4")
