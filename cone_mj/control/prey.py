"""Prey policies by name: the evolved net (assets/prey/) or the Braitenberg baseline."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cone_mj.control.braitenberg import BraitenbergPrey
from cone_mj.control.nets import PREY_SHAPES, PreyNet
from cone_mj.core import paths
from cone_mj.core.checks import one_line
from cone_mj.core.layout import N_IR

ZIP_MAGIC = b"PK\x03\x04"  # an .npz is a zip archive

EVOLVED_PREY_FILE = "prey/evolved_prey.npz"


def evolved_prey_path() -> Path:
    return paths.assets_dir() / EVOLVED_PREY_FILE


def _read_npz(path: Path, name: str) -> dict:
    """Every array of an .npz, read without pickle; ValueError (one line) for anything that is not one."""
    with open(path, "rb") as f:
        head = f.read(4)
    if head != ZIP_MAGIC:
        kind = "an empty file" if not head else "not a zip archive"
        raise ValueError(f"{name} is not an .npz written by numpy.savez ({kind})")
    try:
        with np.load(path, allow_pickle=False) as f:
            return {k: f[k] for k in f.files}
    except Exception as e:  # BadZipFile, zlib.error, EOFError, ValueError (pickled arrays), ...
        reason = one_line(e)
        raise ValueError(f"{name} is damaged or truncated ({type(e).__name__}: {reason})") from None


def load_prey_weights(path: str | Path) -> PreyNet:
    """A PreyNet from an .npz with finite arrays w_hidden (5, N_IR) and w_out (2, 5): PREY_SHAPES."""
    path = Path(path)
    name = f"prey weights file {str(path)!r}"
    if path.suffix != ".npz":
        raise ValueError(f"{name} is not allowed: expected an .npz file")
    if not path.is_file():
        raise ValueError(f"{name} does not exist")
    arrays = _read_npz(path, name)
    missing = [k for k in PREY_SHAPES if k not in arrays]
    if missing:
        raise ValueError(f"{name} lacks {missing}: expected arrays {list(PREY_SHAPES)}")
    read = np.shape(arrays["w_hidden"])[-1:]
    if read and read[0] != N_IR:  # weights evolved for another sensor layout
        raise ValueError(
            f"{name}: its weights read {read[0]} IR sensors, the robot has {N_IR} "
            "(core/sensor_layout.py): evolve a prey for this layout "
            "(python -m cone_mj.experiment.prey_evolution) or use prey=braitenberg"
        )
    try:
        net = PreyNet(arrays["w_hidden"], arrays["w_out"])
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: {e}") from None
    if net.w_hidden.ndim != 2:
        raise ValueError(
            f"{name} holds a batch of nets: expected one of shapes {tuple(PREY_SHAPES.values())}"
        )
    for key in PREY_SHAPES:
        bad = int(np.count_nonzero(~np.isfinite(getattr(net, key))))
        if bad:
            raise ValueError(f"{name} is not allowed: {key} holds {bad} non-finite weights (NaN or inf)")
    return net


def _evolved() -> PreyNet:
    path = evolved_prey_path()
    if not path.is_file():
        raise ValueError(f"prey='evolved' is not available: {path} does not exist; use prey='braitenberg'")
    return load_prey_weights(path)


PREY_POLICIES = {"evolved": _evolved, "braitenberg": BraitenbergPrey}  # the prey registry; the default first


def default_prey() -> str:
    """The environment's default prey: the evolved one once its weights are shipped."""
    return "evolved" if evolved_prey_path().is_file() else "braitenberg"


def make_prey(prey=None):
    """A prey policy from a name in PREY_POLICIES, an .npz path, or a policy object."""
    if prey is None:
        prey = default_prey()
    if isinstance(prey, (str, Path)):
        if str(prey) in PREY_POLICIES:
            return PREY_POLICIES[str(prey)]()
        if str(prey).endswith(".npz"):
            return load_prey_weights(prey)
        raise ValueError(
            f"prey={str(prey)!r} is not allowed: choose one of {', '.join(PREY_POLICIES)} or an .npz file"
        )
    if not hasattr(prey, "act") or not hasattr(prey, "reset"):
        raise ValueError(f"prey={prey!r} is not allowed: a prey policy needs reset(seeds) and act(obs, t)")
    return prey
