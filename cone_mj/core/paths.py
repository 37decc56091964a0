"""Where the shipped data lives: assets/ and conf/, in a checkout or inside the wheel."""

from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent.parent  # the cone_mj package


def _root(name: str) -> Path:
    # In the wheel, hatchling force-includes assets/ and conf/ inside the package;
    # in a checkout they sit beside it at the repository root.
    for candidate in (_PKG / name, _PKG.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"cone_mj data folder {name!r} not found beside {_PKG}")


def assets_dir() -> Path:
    """The assets/ folder (MJCF models, evolved prey weights)."""
    return _root("assets")


CONFIG_NAME = "config"  # Hydra's primary config, conf/config.yaml


def conf_dir() -> Path:
    """The conf/ folder (Hydra config groups)."""
    return _root("conf")


def mjcf(name: str) -> Path:
    """Path of one MJCF file under assets/mjcf/."""
    return assets_dir() / "mjcf" / name
