"""Importing MuJoCo Warp quietly, or one CheckError line saying how to install it: the one door to Warp, below
both the device checks (warp_device) and the simulator (warp_sim)."""

from __future__ import annotations

import os
import sys
import tempfile

from cone_mj.core.checks import CheckError

INSTALL = "pip install -e '.[gpu]'"
NO_DRIVER = (
    "Could not find or load the NVIDIA CUDA driver"  # Warp's native warning on a machine without a GPU
)


def import_warp():
    """(warp, mujoco_warp), with Warp's start-up banner and module-load lines off; CheckError if not
    installed."""
    try:
        import warp as wp
    except ImportError as e:
        raise CheckError("eval", "warp", f"MuJoCo Warp is not installed ({e}); {INSTALL}") from None
    wp.config.log_level = max(wp.config.log_level, wp.LOG_WARNING)
    _init_quietly(wp)
    try:
        import mujoco_warp as mjw
    except ImportError as e:
        raise CheckError("eval", "warp", f"MuJoCo Warp is not installed ({e}); {INSTALL}") from None
    return wp, mjw


def _init_quietly(wp) -> None:
    """wp.init() without its native "no CUDA driver" line (resolve_device says it, in one line, when it
    matters)."""
    if wp._src.context.runtime is not None:
        return
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as caught:
        os.dup2(caught.fileno(), 2)
        try:
            wp.init()
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            caught.seek(0)
            rest = [
                line for line in caught.read().decode(errors="replace").splitlines() if NO_DRIVER not in line
            ]
    if rest:
        print("\n".join(rest), file=sys.stderr)
