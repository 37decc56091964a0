"""The paper's neural controllers: predator recurrent 22-6-2, prey feed-forward 8-5-2 (no biases)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

N_HIDDEN = 6
N_INPUTS = 22  # 8 IR + 8 light + 6 previous hidden activations
NEURON_GENES = N_INPUTS + 2
GENOME_GENES = N_HIDDEN * NEURON_GENES  # 144
PREY_HIDDEN = 5
PREY_SHAPES = {"w_hidden": (PREY_HIDDEN, 8), "w_out": (2, PREY_HIDDEN)}


def sigmoid(x: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.tanh(0.5 * x))  # exact logistic, no overflow


class PredatorNet:
    """Recurrent predator nets, one per (simulation, predator), from genomes (B, n, 144).

    Neuron k of a genome is genes [24k, 24k+24): 22 input weights then 2 output
    weights. Hidden state is zero at the start of each epoch.
    """

    def __init__(self, genomes: np.ndarray):
        g = np.asarray(genomes, dtype=np.float64)
        if g.ndim != 3 or g.shape[-1] != GENOME_GENES:
            raise ValueError(f"predator genomes of shape {g.shape} are not allowed: expected (B, n, {GENOME_GENES})")
        neurons = g.reshape(g.shape[0], g.shape[1], N_HIDDEN, NEURON_GENES)
        self.w_in = np.ascontiguousarray(neurons[..., :N_INPUTS])  # (B, n, 6, 22)
        self.w_out = np.ascontiguousarray(np.swapaxes(neurons[..., N_INPUTS:], -1, -2))  # (B, n, 2, 6)
        self.hidden = np.zeros(g.shape[:2] + (N_HIDDEN,))

    def reset(self, seeds: np.ndarray | None = None) -> None:
        self.hidden = np.zeros_like(self.hidden)

    def act(self, obs, t: int) -> np.ndarray:
        x = np.concatenate([obs.predator_ir, obs.light, self.hidden], axis=-1)  # (B, n, 22)
        self.hidden = sigmoid(np.einsum("bnhi,bni->bnh", self.w_in, x))
        out = sigmoid(np.einsum("bnoh,bnh->bno", self.w_out, self.hidden))
        return 2.0 * out - 1.0


class PreyNet:
    """Feed-forward prey net 8 IR -> 5 sigmoid -> 2 sigmoid, shared by every prey."""

    def __init__(self, w_hidden: np.ndarray, w_out: np.ndarray):
        self.w_hidden = np.asarray(w_hidden, dtype=np.float64)
        self.w_out = np.asarray(w_out, dtype=np.float64)
        for name, arr in (("w_hidden", self.w_hidden), ("w_out", self.w_out)):
            if arr.shape != PREY_SHAPES[name]:
                raise ValueError(f"prey weights {name} of shape {arr.shape} are not allowed: expected {PREY_SHAPES[name]}")

    @classmethod
    def from_genome(cls, genome: np.ndarray) -> PreyNet:
        g = np.asarray(genome, dtype=np.float64).ravel()
        n = PREY_HIDDEN * 8
        if g.size != n + 2 * PREY_HIDDEN:
            raise ValueError(f"prey genome of {g.size} genes is not allowed: expected {n + 2 * PREY_HIDDEN}")
        return cls(g[:n].reshape(PREY_HIDDEN, 8), g[n:].reshape(2, PREY_HIDDEN))

    def reset(self, seeds: np.ndarray | None = None) -> None:
        pass

    def act(self, obs, t: int) -> np.ndarray:
        h = sigmoid(obs.prey_ir @ self.w_hidden.T)
        return 2.0 * sigmoid(h @ self.w_out.T) - 1.0


def load_prey_weights(path: str | Path) -> PreyNet:
    """A PreyNet from an .npz with arrays w_hidden (5, 8) and w_out (2, 5)."""
    path = Path(path)
    if path.suffix != ".npz":
        raise ValueError(f"prey weights file {str(path)!r} is not allowed: expected an .npz file")
    if not path.is_file():
        raise ValueError(f"prey weights file {str(path)!r} does not exist")
    try:
        with np.load(path, allow_pickle=False) as f:
            arrays = {k: f[k] for k in f.files}
    except (OSError, ValueError) as e:
        raise ValueError(f"prey weights file {str(path)!r} is not a readable .npz ({e})") from None
    missing = [k for k in PREY_SHAPES if k not in arrays]
    if missing:
        raise ValueError(f"prey weights file {str(path)!r} lacks {missing}: expected arrays {list(PREY_SHAPES)}")
    return PreyNet(arrays["w_hidden"], arrays["w_out"])
