"""Memory checked before anything is allocated: this machine's free memory, a byte count as text, and the one
refusal when a size would need more (a MemoryError and a half-made run directory otherwise)."""

from __future__ import annotations

import os

from cone_mj.core.checks import CheckError

TOO_LARGE = "too large for this machine"  # the reason of check_fits's CheckError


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


def size_text(n: float) -> str:
    """Bytes as 3 significant digits of kB, MB, GB or TB."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


def check_fits(key: str, value, need: float, what: str, parts: str, available: int | None = None) -> None:
    """CheckError naming `key=value` (reason: too large for this machine) when `what` (e.g. "the run") would
    need more than this machine's free memory: `need` bytes, made of `parts` (their sizes, as text)."""
    available = available_bytes() if available is None else available
    if need <= available:
        return
    raise CheckError(
        key,
        value,
        TOO_LARGE,
        f"{key}={value} is not allowed: {what} would need about {size_text(need)} of memory ({parts}) and "
        f"{size_text(available)} is available",
    )
