"""Optional dependencies: an import that fails because one is missing says, in one line, what to install."""

from __future__ import annotations

import contextlib

# top-level module -> (distribution, the cone_mj extra that installs it)
PROVIDERS = {
    "gymnasium": ("gymnasium", "gym"),
    "pettingzoo": ("pettingzoo", "pettingzoo"),
    "stable_baselines3": ("stable-baselines3", "rl"),
    "torch": ("torch", "rl"),
    "ray": ("ray", "ray"),
    "cma": ("cma", "es"),
}


class MissingDependency(ImportError):
    """An optional dependency of a cone_mj module is not installed (the message names the install line)."""


@contextlib.contextmanager
def needs(who: str):
    """Wrap a module's optional imports: a missing PROVIDERS module becomes one MissingDependency line for
    `who`."""
    try:
        yield
    except ModuleNotFoundError as e:
        top = (e.name or "").split(".")[0]
        if top not in PROVIDERS:
            raise
        dist, extra = PROVIDERS[top]
        raise MissingDependency(
            f"{who} needs {dist}, which is not installed: pip install -e '.[{extra}]' (or pip install {dist})"
        ) from None
