"""cone_mj: a MuJoCo multi-robot pursuit-evasion benchmark and the reference
implementation of CONE, MESP, CCGA and CNE."""

import os

# Offscreen rendering by default (software Mesa works on CPU-only machines);
# must be set before dm_control or mujoco.gl_context is imported.
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"


def load(task, **kwargs):
    """Build a dm_control environment for a registered task (see cone_mj.env.load)."""
    from cone_mj.env import load as _load  # lazy: keeps `import cone_mj.evo` MuJoCo-free

    return _load(task, **kwargs)
