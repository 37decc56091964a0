"""The report's figures as PNG (matplotlib, Agg): learning curves with a 95 % bootstrap band over seeds, Fig.
14/15-style
bars of the fittest teams with sd error bars and significance marks, S and label composition over generations;
and one run's own curves (`run_curves`, the run directory's curves.png)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from cone_mj.analysis.series import name_of, split_series  # noqa: E402
from cone_mj.tasks.behaviour import LABELS  # noqa: E402

CURVES = (
    ("best_fitness", "best fitness"),
    ("max_capture_fitness", "max capture fitness"),
    ("mean_capture_fitness", "mean capture fitness"),
)
DPI = 110


BASELINE_STYLE = {"heuristic": ("lightgrey", "//"), "random": ("whitesmoke", "..")}  # colour, hatch


def _colors(names) -> dict:
    cmap = plt.get_cmap("tab10")
    return {n: cmap(i % 10) for i, n in enumerate(names)}


def band(frame: pd.DataFrame, value: str, x: str = "generation") -> pd.DataFrame:
    """Mean of `value` per x over runs and its 95 % bootstrap confidence interval (percentile, 2,000
    resamples,
    a fixed seed; none for one run). Unlike a t interval it stays within the runs' values: capture fitness
    never
    reads below 0."""
    g = frame.groupby(x)[value]
    out = pd.DataFrame({"mean": g.mean(), "n": g.count()})
    out["low"] = out["high"] = np.nan
    rng = np.random.default_rng(0)
    for n, xs in out.groupby("n").groups.items():
        if n < 2:
            continue
        values = np.stack(
            [frame.loc[frame[x] == v, value].dropna().to_numpy() for v in xs], axis=1
        )  # (n, len(xs))
        means = values[rng.integers(0, n, size=(2000, n))].mean(axis=1)  # (2000, len(xs))
        out.loc[xs, "low"], out.loc[xs, "high"] = np.percentile(means, [2.5, 97.5], axis=0)
    return out


def _save(fig, path: Path) -> Path:
    """The figure written whole or not at all (rundir's atomic_write: a run's curves.png like every run
    file)."""
    import io

    from cone_mj.rundir.files import atomic_write

    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, dpi=DPI, format=Path(path).suffix.lstrip(".") or None)
    plt.close(fig)
    atomic_write(path, buf.getvalue())
    return path


def _short(context: str) -> str:
    """A context as a caption: its keys without the `protocol.` prefix."""
    return context.replace("protocol.", "")


def _context_text(task: str, context: str) -> str:
    """A group's caption: the task and its context one key per line."""
    return "\n".join([task, *(part for part in _short(context).split(", ") if part)])


def learning_curves(
    generations: pd.DataFrame, path: Path, methods: list[str], title: str, by: str = "method"
) -> Path:
    """Best, max capture and mean capture fitness per generation per method: mean and a 95 % bootstrap band
    over
    seeds; a row of panels per context (the bracketed part of a series name), so runs of different arenas or
    budgets are not drawn over each other; the legend beside the panels, never over them."""
    names = list(dict.fromkeys(split_series(m)[0] for m in methods))
    contexts = list(dict.fromkeys(split_series(m)[1] for m in methods if (generations[by] == m).any())) or [
        ""
    ]
    colors = _colors(names)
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
            row[0].set_title(_short(context), fontsize=8, loc="left")
        if row[0].lines:
            row[-1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.suptitle(f"{title}: mean over seeds, 95 % bootstrap band")
    return _save(fig, path)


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
    return _save(bars_figure(table, pairs, methods, ylabel, title, by=by, baselines=baselines), path)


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
    series
    name), '*' over a method significantly above every other one of its group (t-test at the Bonferroni
    threshold). Series named in `baselines` are grey hatched bars, and the heuristic team's mean is a dashed
    line
    across its own group, so a reader sees at once which methods beat the hand-written chaser."""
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
    colors = _colors([n for n in names if not _baseline_of(n, baselines)])
    colors.update(
        {n: BASELINE_STYLE[_baseline_of(n, baselines)][0] for n in names if _baseline_of(n, baselines)}
    )
    most = max(
        int(table.groupby(["task_tag", "_context"]).size().max()) if len(table) else 0, 2
    )  # bars in a group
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


def composition(
    populations: pd.DataFrame, path: Path, methods: list[str], title: str, by: str = "method"
) -> Path:
    """Per method (or series `by`): S of each population over generations (mean over seeds) and the share of
    each behaviour label among the populations' fittest controllers (stacked)."""
    present = [m for m in methods if (populations[by] == m).any()]
    fig, axes = plt.subplots(len(present), 2, figsize=(9, 2.2 * len(present) + 0.9), squeeze=False)
    label_colors = _colors(LABELS)
    n_pops = int(populations["population"].max()) + 1 if len(populations) else 0
    pop_colors = _colors(range(n_pops))
    for (ax_s, ax_l), m in zip(axes, present, strict=True):
        rows = populations[populations[by] == m]
        for i, part in rows.groupby("population"):
            if "S" in part and part["S"].notna().any():
                b = band(part, "S")
                ax_s.plot(b.index, b["mean"], color=pop_colors[i])
        name, context = split_series(m)
        ax_s.set_title(f"{name}  {_short(context)}".strip(), fontsize=8, loc="left")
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
    fig.tight_layout(
        rect=(0, 0.9 / fig.get_figheight(), 1, 1 - 0.5 / fig.get_figheight())
    )  # legend below, title above
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# metrics.csv's columns per panel (docs/algorithms.md): best_fitness is the mean over populations of their
# fittest
# controllers' fitness, max_capture_fitness the best evaluated team's, the means over the generation's
# evaluations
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
    best
    and mean capture fitness (right) per generation."""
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
    return _save(fig, Path(path))
