"""Counting and timing what the host does around Warp: kernel launches, graph launches and host<->device
copies.

`with HostMeter() as m:` patches warp.launch, launch_tiled, capture_launch, copy (counted as a host copy only
between two devices) and wp.array's assign and numpy for its duration (every caller, MuJoCo Warp's included),
so a benchmark or a test reads how many of each a rollout made and how long the host spent inside them;
everything else is the host's own Python.
"""

from __future__ import annotations

import time

from cone_mj.evaluate.warp_import import import_warp

wp, mjw = import_warp()
# MuJoCo Warp's passes
PHYSICS = (
    "step",
    "forward",
    "fwd_kinematics",
    "collision",
    "sensor_pos",
    "reset_data",
)
LAUNCHES = ("launch", "launch_tiled", "capture_launch")
# wp.array methods that move data between host and device (numpy: device to host)
COPIES = (
    "assign",
    "numpy",
)


class HostMeter:
    """Counts (calls) and seconds (wall, inside the calls) of launches and copies while active."""

    def __init__(self):
        self.counts = {k: 0 for k in (*PHYSICS, *LAUNCHES, "copy", *COPIES, "device_copy")}
        self.seconds = {"physics": 0.0, "launches": 0.0, "copies": 0.0}  # physics: inside MuJoCo Warp's calls
        self._saved: list = []
        self._depth = 0  # a copy inside a launch (or the reverse) is timed once

    def _wrap(self, name: str, fn, kind: str):
        def wrapped(*args, **kwargs):
            if name == "copy" and _same_device(*args[:2]):
                name_ = "device_copy"  # within one device's memory (MuJoCo Warp's own): no host transfer
            else:
                name_ = name
            self.counts[name_] += 1
            if self._depth:
                return fn(*args, **kwargs)
            self._depth += 1
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.seconds[kind] += time.perf_counter() - t
                self._depth -= 1

        return wrapped

    def __enter__(self) -> HostMeter:
        for name in PHYSICS:
            self._patch(mjw, name, "physics")
        for name in LAUNCHES:
            self._patch(wp, name, "launches")
        self._patch(wp, "copy", "copies")
        for name in COPIES:
            self._patch(wp.array, name, "copies")
        return self

    def _patch(self, owner, name: str, kind: str) -> None:
        fn = getattr(owner, name)
        self._saved.append((owner, name, fn))
        setattr(owner, name, self._wrap(name, fn, kind))

    def __exit__(self, *exc) -> None:
        for owner, name, fn in reversed(self._saved):
            setattr(owner, name, fn)
        self._saved.clear()

    @property
    def launches(self) -> int:
        return sum(self.counts[k] for k in LAUNCHES)

    @property
    def copies(self) -> int:
        return self.counts["copy"] + sum(self.counts[k] for k in COPIES)


def _same_device(dest=None, src=None) -> bool:
    return isinstance(dest, wp.array) and isinstance(src, wp.array) and dest.device == src.device


@wp.kernel
def _empty(x: wp.array(dtype=wp.int32)):
    pass


def launch_cost(device: str = "cpu", n: int = 2000) -> float:
    """Seconds of host time one wp.launch costs (an empty kernel of one thread: the call, not the work)."""
    x = wp.zeros(1, dtype=wp.int32, device=device)
    wp.launch(_empty, dim=1, inputs=[x], device=device)
    wp.synchronize_device(device)
    t = time.perf_counter()
    for _ in range(n):
        wp.launch(_empty, dim=1, inputs=[x], device=device)
    return (time.perf_counter() - t) / n
