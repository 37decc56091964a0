"""cone_mj: a MuJoCo multi-robot pursuit-evasion benchmark and the reference
implementation of CONE, MESP, CCGA and CNE."""

import warnings

from cone_mj.core.gl import choose_backend

# Offscreen rendering by default (software Mesa works on CPU-only machines); it must be
# chosen before mujoco or dm_control is imported: a warning says so when it is too late.
if (_late := choose_backend()) is not None:
    warnings.warn(_late, RuntimeWarning, stacklevel=2)

__version__ = "0.1.0"


def load(task, **kwargs):
    """Build a dm_control environment for a registered task (see cone_mj.env.load)."""
    from cone_mj.env import load as _load  # lazy: keeps `import cone_mj.evo` MuJoCo-free

    return _load(task, **kwargs)
