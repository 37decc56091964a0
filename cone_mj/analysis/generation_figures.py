"""The report's figures over generations: learning curves with a 95 % bootstrap band over seeds (a row of
panels per context), and S and behaviour-label composition of the populations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from cone_mj.analysis.plotting import DPI, palette, plt, save, short
from cone_mj.analysis.series import split_series
from cone_mj.tasks.behaviour import LABELS

CURVES = (
    ("best_fitness", "best fitness"),
    ("max_capture_fitness", "max capture fitness"),
    ("mean_capture_fitness", "mean capture fitness"),
)


def band(frame: pd.DataFrame, value: str, x: str = "generation") -> pd.DataFrame:
    """Mean of `value` per x over runs and its 95 % bootstrap confidence interval (percentile, 2,000
    resamples, a fixed seed; none for one run). Unlike a t interval it stays within the runs' values: capture
    fitness never reads below 0."""
    g = frame.groupby(x)[value]
    out = pd.DataFrame({"mean": g.mean(), "n": g.count()})
    out["low"] = out["high"] = np.nan
    rng = np.random.default_rng(0)
    for n, xs in out.groupby("n").groups.items():
        if n < 2:
            continue
        # (n, len(xs))
        values = np.stack([frame.loc[frame[x] == v, value].dropna().to_numpy() for v in xs], axis=1)
        means = values[rng.integers(0, n, size=(2000, n))].mean(axis=1)  # (2000, len(xs))
        out.loc[xs, "low"], out.loc[xs, "high"] = np.percentile(means, [2.5, 97.5], axis=0)
    return out


def learning_curves(
    generations: pd.DataFrame, path: Path, methods: list[str], title: str, by: str = "method"
) -> Path:
    """Best, max capture and mean capture fitness per generation per method: mean and a 95 % bootstrap band
    over seeds; a row of panels per context (the bracketed part of a series name), so runs of different
    arenas or budgets are not drawn over each other; the legend beside the panels, never over them."""
    names = list(dict.fromkeys(split_series(m)[0] for m in methods))
    contexts = list(dict.fromkeys(split_series(m)[1] for m in methods if (generations[by] == m).any())) or [
        ""
    ]
    colors = palette(names)
    fig, axes = plt.subplots(
        len(contexts),
        len(CURVES),
        figsize=(4.2 * len(CURVES) + 1.6, 3.0 * len(contexts) + 0.4),
        squeeze=False,
    )
    for row, context in zip(axes, contexts, strict=True):
        for ax, (col, label) in zip(row, CURVES, strict=True):
            for m in methods:
                name, ctx = split_series(m)
                rows = generations[generations[by] == m]
                if ctx != context or rows.empty or col not in rows:
                    continue
                b = band(rows, col)
                n = rows["seed"].nunique()
                ax.plot(b.index, b["mean"], color=colors[name], label=f"{name} ({n} seed{'s' * (n != 1)})")
                ax.fill_between(b.index, b["low"], b["high"], color=colors[name], alpha=0.2, linewidth=0)
            ax.set_xlabel("generation")
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        if context:
            row[0].set_title(short(context), fontsize=8, loc="left")
        if row[0].lines:
            row[-1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.suptitle(f"{title}: mean over seeds, 95 % bootstrap band")
    return save(fig, path)


def composition(
    populations: pd.DataFrame, path: Path, methods: list[str], title: str, by: str = "method"
) -> Path:
    """Per method (or series `by`): S of each population over generations (mean over seeds) and the share of
    each behaviour label among the populations' fittest controllers (stacked)."""
    present = [m for m in methods if (populations[by] == m).any()]
    fig, axes = plt.subplots(len(present), 2, figsize=(9, 2.2 * len(present) + 0.9), squeeze=False)
    label_colors = palette(LABELS)
    n_pops = int(populations["population"].max()) + 1 if len(populations) else 0
    pop_colors = palette(range(n_pops))
    for (ax_s, ax_l), m in zip(axes, present, strict=True):
        rows = populations[populations[by] == m]
        for i, part in rows.groupby("population"):
            if "S" in part and part["S"].notna().any():
                b = band(part, "S")
                ax_s.plot(b.index, b["mean"], color=pop_colors[i])
        name, context = split_series(m)
        ax_s.set_title(f"{name}  {short(context)}".strip(), fontsize=8, loc="left")
        ax_s.set_ylabel("S (mean over seeds)", fontsize=8)
        ax_s.set_ylim(0, 1)
        ax_s.grid(alpha=0.3)
        if "label" in rows:
            share = pd.crosstab(rows["generation"], rows["label"], normalize="index")
            order = [lab for lab in LABELS if lab in share.columns] + [
                c for c in share.columns if c not in LABELS
            ]
            ax_l.stackplot(
                share.index, *[share[c] for c in order], colors=[label_colors.get(c, "grey") for c in order]
            )
        ax_l.set_ylabel("label share", fontsize=8)
        ax_l.set_ylim(0, 1)
        for ax in (ax_s, ax_l):
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in axes[-1]:
        ax.set_xlabel("generation")
    handles = [plt.Line2D([], [], color=pop_colors[i]) for i in range(n_pops)]
    handles += [plt.Rectangle((0, 0), 1, 1, color=label_colors[lab]) for lab in LABELS]
    names = [f"pop {i}" for i in range(n_pops)] + list(LABELS)
    fig.legend(handles, names, loc="lower center", ncol=min(len(names), 8), fontsize=8, frameon=False)
    fig.suptitle(
        f"{title}: S per population (left), behaviour labels of the populations' fittest controllers (right)",
        fontsize=10,
    )
    # legend below, title above
    fig.tight_layout(rect=(0, 0.9 / fig.get_figheight(), 1, 1 - 0.5 / fig.get_figheight()))
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
