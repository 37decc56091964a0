"""eval=warp's checks before anything runs: MuJoCo Warp importable, the device there, nworld within its
memory.

Each check raises CheckError (one line naming the eval.* key). Warp is
imported only through `warp_import`, by the warp modules, never by `import cone_mj`.
"""

from __future__ import annotations

import re

from cone_mj.core.checks import CheckError
from cone_mj.evaluate.warp_import import import_warp

DEFAULT_NWORLD = {"cpu": 256, "cuda": 8192}  # worlds per batch when eval.nworld is null
MEMORY_SHARE = 0.8  # at most this share of the device's free memory goes to the worlds' data
WARP_PACKAGES = ("mujoco-warp", "warp-lang")  # eval=warp's numbers depend on these too (versions.json)
_DEVICE = re.compile(r"cpu|cuda(:[0-9]+)?")


def resolve_device(device) -> str:
    """The Warp device name for eval.device (cpu, cuda, cuda:N), checked against this machine's GPUs."""
    if not isinstance(device, str) or not _DEVICE.fullmatch(device):
        raise CheckError("eval.device", device, "choose cpu, cuda or cuda:N")
    if device == "cpu":
        return device
    wp, _ = import_warp()
    count = wp.get_cuda_device_count()
    if count == 0:
        raise CheckError(
            "eval.device",
            device,
            "Warp sees no CUDA GPU on this machine (no driver or no device); use eval.device=cpu",
        )
    index = int(device.partition(":")[2] or 0)
    if index >= count:
        have = ", ".join(f"cuda:{i}" for i in range(count))
        raise CheckError(
            "eval.device", device, f"this machine has {count} CUDA device{'s' * (count > 1)} ({have})"
        )
    return f"cuda:{index}"


def default_nworld(device: str) -> int:
    return DEFAULT_NWORLD["cpu" if device == "cpu" else "cuda"]


def free_bytes(device: str) -> int:
    """Memory the device has free now: the GPU's free memory, or the host's MemAvailable for cpu."""
    if device == "cpu":
        with open("/proc/meminfo") as f:
            info = dict(line.split(":", 1) for line in f)
        return int(info["MemAvailable"].split()[0]) * 1024
    wp, _ = import_warp()
    return int(wp.get_device(device).free_memory)


def check_nworld(model, nworld: int, n_robots: int, device: str) -> int:
    """Estimated bytes of nworld worlds on device; CheckError when they would not fit in MEMORY_SHARE of its
    free memory."""
    from cone_mj.evaluate.warp_sim import data_bytes

    need = data_bytes(model, nworld, n_robots, device)
    free = free_bytes(device)
    if need > MEMORY_SHARE * free:
        per_world = need / nworld
        most = int(MEMORY_SHARE * free / per_world)
        raise CheckError(
            "eval.nworld",
            nworld,
            f"{nworld} worlds need about {need / 1e9:.1f} GB on {device}, which "
            f"has {free / 1e9:.1f} GB free: at most about {most} worlds of this task fit",
        )
    return need
