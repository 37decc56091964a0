"""The device arrays of one batch of the device loop (controller state, accumulators, readings, the results
row): their shapes, their reset before a batch, the batch's inputs staged for one upload, and the results row
read back as EpochResults."""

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
class Staging:
    """A batch's inputs packed into one uint32 array, so the host uploads them in one copy; the device reads
    each slot through a zero-copy view of it (uint64 slots start on 8 bytes)."""

    words: object  # the device's uint32 array
    host: np.ndarray  # its host twin, filled slot by slot
    slots: dict  # name: (first word, end word, numpy dtype, shape)
    views: dict  # name: the device array viewing its slot

    def put(self, name: str, values: np.ndarray) -> int:
        """Write a slot's values into the host twin (cast to its dtype); returns the slot's end word."""
        a, b, dtype, shape = self.slots[name]
        self.host[a:b].view(dtype).reshape(shape)[...] = values
        return b

    def upload(self, end: int) -> None:
        """The one host-to-device copy of a batch: the words up to end (the last slot filled)."""
        self.words[:end].assign(self.host[:end])


def allocate_staging(slots: dict, device) -> Staging:
    """A staging array for slots {name: (shape, numpy dtype)} in that order, its views on the device."""
    layout, at = {}, 0
    for name, (shape, dtype) in slots.items():
        words = np.dtype(dtype).itemsize // 4
        at += at % words  # 8-byte slots on an even word
        layout[name] = (at, at + int(np.prod(shape)) * words, np.dtype(dtype), shape)
        at = layout[name][1]
    base = wp.zeros(max(at, 1), dtype=wp.uint32, device=device)
    views = {
        name: wp.array(
            ptr=base.ptr + 4 * a, dtype=wp.dtype_from_numpy(d), shape=shape, device=device, copy=False
        )
        for name, (a, _, d, shape) in layout.items()
    }
    return Staging(base, np.zeros(max(at, 1), dtype=np.uint32), layout, views)


@dataclasses.dataclass
class Buffers:
    """The device state of one batch size: controller state, accumulators, readings and the results row, and
    the staging its inputs (start poses, noise seeds, genotypes) are uploaded through."""

    arrays: dict
    staging: Staging
    graph: object = None

    def __getattr__(self, name):
        try:
            return self.arrays[name]
        except KeyError:
            raise AttributeError(name) from None


def allocate_buffers(
    n: int, npred: int, n_robots: int, n_labels: int, device, nq: int, prey_genes=None
) -> Buffers:
    """The zeroed device arrays of a batch of n worlds of nq coordinates; prey_genes: the shape of one
    world's prey net when each world has its own (uploaded with the batch), else None."""
    R, L = n_robots, n_labels
    inputs = {"qpos": ((n, nq), np.float32), "prey_seeds": ((n,), np.uint64)}
    if prey_genes is not None:
        inputs["prey_weights"] = ((n, *prey_genes), np.float32)
    inputs["genomes"] = ((n, npred, N_HIDDEN, NEURON_GENES), np.float32)  # last: the heuristic uploads none
    staging = allocate_staging(inputs, device)
    shapes = {
        "hidden": ((n, npred, N_HIDDEN), wp.float32),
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
    arrays = {k: wp.zeros(s, dtype=t, device=device) for k, (s, t) in shapes.items()}
    arrays.update({k: v for k, v in staging.views.items() if k != "qpos"})
    return Buffers(arrays, staging)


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
