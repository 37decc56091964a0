"""What every figure shares: pyplot on the Agg backend (no display needed), the resolution, colours per name,
captions of a context, and the atomic save (a figure is written whole or not at all)."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from cone_mj.rundir.files import atomic_write  # noqa: E402

DPI = 110

__all__ = ["DPI", "palette", "plt", "save", "short"]


def palette(names) -> dict:
    """A tab10 colour per name, in the order given."""
    cmap = plt.get_cmap("tab10")
    return {n: cmap(i % 10) for i, n in enumerate(names)}


def save(fig, path: Path) -> Path:
    """The figure written whole or not at all (rundir's atomic_write: a run's curves.png like every run
    file)."""
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, dpi=DPI, format=Path(path).suffix.lstrip(".") or None)
    plt.close(fig)
    atomic_write(path, buf.getvalue())
    return path


def short(context: str) -> str:
    """A context as a caption: its keys without the `protocol.` and `method.params.` prefixes (a bar group's
    caption is as wide as its bars: `method.params.credit=participations` ran into its neighbour's)."""
    return context.replace("protocol.", "").replace("method.params.", "")
