"""Prey policies by name: the evolved net (assets/prey/) or the Braitenberg baseline."""

from __future__ import annotations

from pathlib import Path

from cone_mj.control.braitenberg import BraitenbergPrey
from cone_mj.control.nets import PreyNet, load_prey_weights
from cone_mj.core import paths

EVOLVED_PREY_FILE = "prey/evolved_prey.npz"


def evolved_prey_path() -> Path:
    return paths.assets_dir() / EVOLVED_PREY_FILE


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
        raise ValueError(f"prey={str(prey)!r} is not allowed: choose one of {', '.join(PREY_POLICIES)} or an .npz file")
    if not hasattr(prey, "act") or not hasattr(prey, "reset"):
        raise ValueError(f"prey={prey!r} is not allowed: a prey policy needs reset(seeds) and act(obs, t)")
    return prey
