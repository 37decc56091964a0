"""The paper's neural controllers: predator recurrent 22-6-2, prey feed-forward 8-5-2 (no biases).

The sizes are core/layout.py's (22 = N_INPUTS, 8 = N_IR with the shipped sensors).
"""

from __future__ import annotations

import numpy as np

from cone_mj.core.layout import CONTROLLER_GENES as GENOME_GENES
from cone_mj.core.layout import (
    N_HIDDEN,
    N_INPUTS,
    N_IR,
    N_OUTPUTS,
    NEURON_GENES,
    PREY_GENES,
    PREY_HIDDEN,
    PREY_NEURON_GENES,
)

PREY_SHAPES = {"w_hidden": (PREY_HIDDEN, N_IR), "w_out": (N_OUTPUTS, PREY_HIDDEN)}


def sigmoid(x: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.tanh(0.5 * x))  # exact logistic, no overflow


def _sigmoid_(x: np.ndarray) -> np.ndarray:
    """sigmoid(x) computed in place in x (a fresh float array), the same operations in the same order."""
    x *= 0.5
    np.tanh(x, out=x)
    x += 1.0
    x *= 0.5
    return x


class PredatorNet:
    """Recurrent predator nets, one per (simulation, predator), from genomes (B, n, controller_genes) (default
    144).

    Neuron k of a genome is genes [24k, 24k+24): N_INPUTS = 22 input weights then 2 output
    weights. Hidden state is zero at the start of each epoch.
    """

    def __init__(self, genomes: np.ndarray):
        g = np.asarray(genomes, dtype=np.float64)
        if g.ndim != 3 or g.shape[-1] != GENOME_GENES:
            raise ValueError(
                f"predator genomes of shape {g.shape} are not allowed: expected (B, n, {GENOME_GENES})"
            )
        neurons = g.reshape(g.shape[0], g.shape[1], N_HIDDEN, NEURON_GENES)
        self.w_in = np.ascontiguousarray(neurons[..., :N_INPUTS])  # (B, n, N_HIDDEN, N_INPUTS)
        self.w_out = np.ascontiguousarray(np.swapaxes(neurons[..., N_INPUTS:], -1, -2))  # (B, n, 2, N_HIDDEN)
        self.hidden = np.zeros(g.shape[:2] + (N_HIDDEN,))

    def reset(self, seeds: np.ndarray | None = None) -> None:
        self.hidden = np.zeros_like(self.hidden)

    def act(self, obs, t: int) -> np.ndarray:
        x = np.concatenate([obs.predator_ir, obs.light, self.hidden], axis=-1)  # (B, n, N_INPUTS)
        self.hidden = _sigmoid_(np.einsum("bnhi,bni->bnh", self.w_in, x))
        # 2 sigmoid(z) - 1 = 2 (0.5 (1 + tanh(z / 2))) - 1 = (1 + tanh(z / 2)) - 1 bit for bit:
        # halving and doubling 1 + tanh (0 or at least 2**-53) are exact.
        out = np.einsum("bnoh,bnh->bno", self.w_out, self.hidden)
        out *= 0.5
        np.tanh(out, out=out)
        out += 1.0
        out -= 1.0
        return out


class PreyNet:
    """Feed-forward prey net N_IR (8) IR -> 5 sigmoid -> 2 sigmoid (no biases).

    Weights PREY_SHAPES ((5, N_IR) and (2, 5)) are shared by every prey of every
    simulation; batched weights (B, 5, N_IR) and (B, 2, 5) give each simulation
    its own net (prey evolution).
    """

    def __init__(self, w_hidden: np.ndarray, w_out: np.ndarray):
        self.w_hidden = np.asarray(w_hidden, dtype=np.float64)
        self.w_out = np.asarray(w_out, dtype=np.float64)
        for name, arr in (("w_hidden", self.w_hidden), ("w_out", self.w_out)):
            if arr.shape[-2:] != PREY_SHAPES[name] or arr.ndim not in (2, 3):
                raise ValueError(
                    f"prey weights {name} of shape {arr.shape} are not allowed: expected {PREY_SHAPES[name]}"
                )

    @classmethod
    def from_genomes(cls, genomes: np.ndarray) -> PreyNet:
        """Nets from genomes (..., PREY_GENES): neuron k is genes [10k, 10k+10), N_IR input then 2 output
        weights."""
        g = np.asarray(genomes, dtype=np.float64)
        if g.shape[-1] != PREY_GENES:
            raise ValueError(f"prey genome of {g.shape[-1]} genes is not allowed: expected {PREY_GENES}")
        neurons = g.reshape(g.shape[:-1] + (PREY_HIDDEN, PREY_NEURON_GENES))
        return cls(neurons[..., :N_IR], np.swapaxes(neurons[..., N_IR:], -1, -2))

    def genome(self) -> np.ndarray:
        """The PREY_GENES genes of an unbatched net, in from_genomes' layout."""
        return np.concatenate([self.w_hidden, self.w_out.T], axis=-1).ravel()

    def reset(self, seeds: np.ndarray | None = None) -> None:
        pass

    def act(self, obs, t: int) -> np.ndarray:
        ir = obs.prey_ir  # (B, m, N_IR)
        if self.w_hidden.ndim == 2:
            h = sigmoid(ir @ self.w_hidden.T)
            return 2.0 * sigmoid(h @ self.w_out.T) - 1.0
        h = sigmoid(np.einsum("bhi,bmi->bmh", self.w_hidden, ir))
        return 2.0 * sigmoid(np.einsum("boh,bmh->bmo", self.w_out, h)) - 1.0
