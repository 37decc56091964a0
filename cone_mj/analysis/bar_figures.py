"""Fig. 14/15-style bars of the fittest teams: a group per task and context, sd error bars, a '*' over a
method significantly above the rest of its group, the baselines grey and hatched."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cone_mj.analysis.plotting import palette, plt, save, short
from cone_mj.analysis.series import name_of, split_series

BASELINE_STYLE = {"heuristic": ("lightgrey", "//"), "random": ("whitesmoke", "..")}  # colour, hatch


def _context_text(task: str, context: str) -> str:
    """A group's caption: the task and its context one key per line."""
    return "\n".join([task, *(part for part in short(context).split(", ") if part)])


def _marks(pairs: pd.DataFrame, task, method: str, present: list[str]) -> str:
    """'*' when `method` is significantly higher than every other method present for this task (t-test,
    Bonferroni threshold)."""
    if pairs is None or pairs.empty or len(present) < 2:
        return ""
    rows = pairs[pairs["task_tag"] == task]
    for other in present:
        if other == method:
            continue
        hit = rows[
            ((rows["a"] == method) & (rows["b"] == other)) | ((rows["a"] == other) & (rows["b"] == method))
        ]
        if hit.empty:
            return ""
        r = hit.iloc[0]
        higher = (r["mean_a"] > r["mean_b"]) == (r["a"] == method)
        if not (r["t_significant"] and higher):
            return ""
    return "*"


def _baseline_of(series: str, baselines) -> str | None:
    name = name_of(series)
    return name if name in baselines else None


def bars(
    table: pd.DataFrame,
    pairs: pd.DataFrame | None,
    methods: list[str],
    path: Path,
    ylabel: str,
    title: str,
    by: str = "method",
    baselines=(),
) -> Path:
    """Grouped bars (Fig. 14/15 style), written to `path`: see bars_figure."""
    return save(bars_figure(table, pairs, methods, ylabel, title, by=by, baselines=baselines), path)


def bars_figure(
    table: pd.DataFrame,
    pairs: pd.DataFrame | None,
    methods: list[str],
    ylabel: str,
    title: str,
    by: str = "method",
    baselines=(),
):
    """Mean per method with sd error bars, a group of bars per task and context (the bracketed part of a
    series name), '*' over a method significantly above every other one of its group (t-test at the Bonferroni
    threshold). Series named in `baselines` are grey hatched bars, and the heuristic team's mean is a dashed
    line across its own group, so a reader sees at once which methods beat the hand-written chaser."""
    names = list(dict.fromkeys(split_series(m)[0] for m in methods))
    tasks = list(dict.fromkeys(table["task_tag"]))
    contexts = list(dict.fromkeys(split_series(m)[1] for m in methods))
    table = table[table[by].isin(methods)].assign(
        _name=lambda t: t[by].map(lambda s: split_series(s)[0]),
        _context=lambda t: t[by].map(lambda s: split_series(s)[1]),
    )
    groups = sorted(
        set(zip(table["task_tag"], table["_context"], strict=True)),
        key=lambda g: (tasks.index(g[0]), contexts.index(g[1])),
    )
    colors = palette([n for n in names if not _baseline_of(n, baselines)])
    colors.update(
        {n: BASELINE_STYLE[_baseline_of(n, baselines)][0] for n in names if _baseline_of(n, baselines)}
    )
    # bars in a group
    most = max(int(table.groupby(["task_tag", "_context"]).size().max()) if len(table) else 0, 2)
    width = 0.8 / most
    fig, ax = plt.subplots(figsize=(max(8.0, 0.3 * len(groups) * most + 3.5), 4.2))
    top = float(np.nanmax((table["mean"] + table["sd"].fillna(0)).to_numpy())) if len(table) else 1.0
    top = top if top > 0 else 1.0
    labelled: set[str] = set()
    for i, (task, context) in enumerate(groups):
        rows = table[(table["task_tag"] == task) & (table["_context"] == context)]
        rows = rows.set_index("_name").loc[[n for n in names if n in set(rows["_name"])]]
        present = [s for s in rows[by] if not _baseline_of(s, baselines)]
        for j, (name, r) in enumerate(rows.iterrows()):
            x, mean, sd = (
                i + (j - (len(rows) - 1) / 2) * width,
                float(r["mean"]),
                float(np.nan_to_num(r["sd"])),
            )
            kind = _baseline_of(name, baselines)
            ax.bar(
                x,
                mean,
                width,
                yerr=sd,
                capsize=3,
                color=colors[name],
                label=None if name in labelled else name,
                hatch=BASELINE_STYLE[kind][1] if kind else None,
                edgecolor="dimgrey" if kind else None,
            )
            labelled.add(name)
            if kind == "heuristic":
                ax.hlines(
                    mean,
                    i - 0.45,
                    i + 0.45,
                    colors="black",
                    linestyles="--",
                    linewidth=1,
                    label=None if "line" in labelled else "heuristic team (mean)",
                )
                labelled.add("line")
            mark = "" if kind else _marks(pairs, task, r[by], present)
            if mark:
                ax.text(x, mean + sd + 0.03 * top, mark, ha="center", va="bottom", fontsize=12)
    ax.set_xticks(range(len(groups)), [_context_text(t, c) for t, c in groups], fontsize=8)
    ax.set_ylabel(ylabel)
    ax.set_ylim(0, top * 1.15)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(title, fontsize=10)
    fig.tight_layout()  # room for the legend beside the axes
    return fig
