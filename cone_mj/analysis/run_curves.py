"""One run's own curves from its metrics.csv (the run directory's curves.png, drawn at the end of a run)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
from matplotlib.ticker import MaxNLocator

from cone_mj.analysis.plotting import plt, save

# metrics.csv's columns per panel (docs/algorithms.md): best_fitness is the mean over populations of their
# fittest controllers' fitness, max_capture_fitness the best evaluated team's, the means over the
# generation's evaluations
RUN_PANELS = (
    (
        ("best_fitness", "best: fittest controllers"),
        ("mean_fitness", "mean of the evaluated teams"),
        "fitness",
    ),
    (
        ("max_capture_fitness", "best evaluated team"),
        ("mean_capture_fitness", "mean of the evaluated teams"),
        "capture fitness\n(iterations immobilized, the paper's)",
    ),
)


def run_curves(metrics_csv: str | Path, path: str | Path, title: str) -> Path:
    """One run's curves from its metrics.csv (a run directory's curves.png): best and mean fitness (left),
    best and mean capture fitness (right) per generation."""
    rows = pd.read_csv(metrics_csv)
    if rows.empty:
        raise ValueError(f"{metrics_csv}: no generations to draw")
    fig, axes = plt.subplots(1, len(RUN_PANELS), figsize=(9.0, 3.6))
    for ax, (*series, label) in zip(axes, RUN_PANELS, strict=True):
        for (col, name), style in zip(series, ("-", "--"), strict=True):
            ax.plot(
                rows["generation"],
                pd.to_numeric(rows[col], errors="coerce"),
                style,
                marker="o" if len(rows) < 30 else None,
                markersize=3,
                label=name,
            )
        ax.set_xlabel("generation")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    return save(fig, Path(path))
