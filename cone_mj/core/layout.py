"""The robot's controller interface and the genome layouts built on it (docs/interfaces.md).

The sensor counts are the lengths of core/sensor_layout.py's angle tuples; every size below follows
from them. With the shipped 8 IR and 8 light sensors: predator: 8 + 8 inputs, 6 recurrent sigmoid
hidden units, 2 wheel outputs, no biases: a neuron genotype is 24 genes (22 input weights: IR, light,
previous hidden activations; then 2 output weights); a controller is 6 neurons = 144 genes, neuron k
at genes [24k, 24k + 24). Prey (Sect. 3.5.1): 8 IR inputs, 5 hidden, 2 outputs: 5 neurons of 10 genes
= 50 genes. The world, the controllers and the methods read these numbers here.
"""

from __future__ import annotations

import numpy as np

from cone_mj.core import sensor_layout

N_IR, N_LIGHT = len(sensor_layout.IR_ANGLES_DEG), len(sensor_layout.LIGHT_ANGLES_DEG)  # sensors per robot
N_OUTPUTS = 2  # wheels
N_HIDDEN = 6  # predator hidden units
N_INPUTS = N_IR + N_LIGHT + N_HIDDEN  # 22: sensors then the previous hidden activations
NEURON_GENES = N_INPUTS + N_OUTPUTS  # 24
CONTROLLER_GENES = N_HIDDEN * NEURON_GENES  # 144
PREY_HIDDEN = 5
PREY_NEURON_GENES = N_IR + N_OUTPUTS  # 10
PREY_GENES = PREY_HIDDEN * PREY_NEURON_GENES  # 50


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


WHEELS = ("left", "right")  # the predator net's outputs, in order (world/builder.py: the actuators)


def gene_names() -> tuple[str, ...]:
    """What each of a predator's genes is, in the order control/nets.PredatorNet reads them: hidden neuron k
    is genes [24k, 24k + 24), its input weights from the IR sensors, the light sensors and the previous
    hidden activations, then its weights to the two wheel outputs."""
    inputs = (
        [f"ir{i}" for i in range(N_IR)]
        + [f"light{i}" for i in range(N_LIGHT)]
        + [f"hidden{j}" for j in range(N_HIDDEN)]
    )
    return tuple(f"h{k}.{name}" for k in range(N_HIDDEN) for name in inputs + [f"to_{w}" for w in WHEELS])
