"""The device arrays of one batch of the device loop (controller state, accumulators, readings, the results
row): their shapes, their reset before a batch, and the results row read back as EpochResults."""

from __future__ import annotations

import dataclasses

import numpy as np

from cone_mj.core.layout import N_HIDDEN, N_IR, N_LIGHT, NEURON_GENES
from cone_mj.evaluate.rollout import EpochResults
from cone_mj.evaluate.warp_import import import_warp

wp, _ = import_warp()
# the arrays zeroed before every batch (reset_buffers; prev, capture_time and going start at -1, -1, 1)
ZEROED = (
    "hidden",
    "clock",
    "done",
    "counts",
    "switches",
    "possible",
    "capture",
    "approach",
    "idle_count",
    "steps",
)


@dataclasses.dataclass
class Buffers:
    """The device state of one batch size: controller state, accumulators, readings and the results row."""

    arrays: dict
    graph: object = None

    def __getattr__(self, name):
        try:
            return self.arrays[name]
        except KeyError:
            raise AttributeError(name) from None


def allocate_buffers(n: int, npred: int, n_robots: int, n_labels: int, device) -> Buffers:
    """The zeroed device arrays of a batch of n worlds."""
    R, L = n_robots, n_labels
    shapes = {
        "genomes": ((n, npred, N_HIDDEN, NEURON_GENES), wp.float32),
        "hidden": ((n, npred, N_HIDDEN), wp.float32),
        "prey_seeds": ((n,), wp.uint64),
        "clock": ((1,), wp.int32),
        "going": ((1,), wp.int32),
        "done": ((n,), wp.int32),
        "prev": ((n, npred), wp.int32),
        "counts": ((n, npred, L), wp.int32),
        "switches": ((n, npred), wp.int32),
        "possible": ((n, npred), wp.int32),
        "ir": ((n, R, N_IR), wp.float32),
        "light": ((n, npred, N_LIGHT), wp.float32),
        "command": ((n, R, 2), wp.float32),
        "start_xy": ((n, R, 2), wp.float32),
        "proximity": ((n, npred), wp.float32),
        "capture": ((n,), wp.float64),
        "approach": ((n,), wp.float64),
        "idle_count": ((n, npred), wp.int32),
        "capture_time": ((n,), wp.int32),
        "steps": ((n,), wp.int32),
        "out": ((n, npred * (3 + L) + 4), wp.float64),
    }
    return Buffers({k: wp.zeros(s, dtype=t, device=device) for k, (s, t) in shapes.items()})


def reset_buffers(bufs: Buffers) -> None:
    """Accumulators and the controller state at their start values, on the device (no copy)."""
    for name in ZEROED:
        bufs.arrays[name].zero_()
    bufs.prev.fill_(-1)
    bufs.capture_time.fill_(-1)
    bufs.going.fill_(1)


def read_results(out: np.ndarray, npred: int, n_labels: int) -> EpochResults:
    """The downloaded results rows (gather's layout) split into EpochResults."""
    L = n_labels
    cols = np.cumsum([0, npred, 1, 1, npred, npred, npred * L, 1])
    part = [out[:, a:b] for a, b in zip(cols[:-1], cols[1:], strict=True)]
    as_int = lambda a: np.rint(a).astype(np.int64)  # noqa: E731
    return EpochResults(
        fitness=part[0],
        capture=part[1][:, 0],
        capture_time=as_int(part[2][:, 0]),
        switches=as_int(part[3]),
        possible=as_int(part[4]),
        label_counts=as_int(part[5]).reshape(-1, npred, L),
        iterations=int(part[6].sum()),
    )
