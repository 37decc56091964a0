"""The learning curves' band over seeds: a confidence interval of the mean that stays within the runs'
values."""

import numpy as np
import pandas as pd

from cone_mj.analysis import bar_figures, generation_figures
from cone_mj.analysis.generation_figures import band


def frame(values_by_generation):
    return pd.DataFrame(
        [
            {"generation": g, "seed": s, "v": v}
            for g, vs in enumerate(values_by_generation)
            for s, v in enumerate(vs)
        ]
    )


def test_band_contains_the_mean_and_stays_within_the_values():
    data = [[0.0, 0.0, 12.0], [0.0, 3.0, 5.0, 40.0, 1.0], [2.0, 2.0, 2.0]]
    b = band(frame(data), "v")
    for g, vs in enumerate(data):
        assert min(vs) <= b.loc[g, "low"] <= np.mean(vs) <= b.loc[g, "high"] <= max(vs)
    assert b.loc[0, "low"] >= 0  # a t interval would read below 0 here (mean 4, sd 6.9, n 3)
    assert b.loc[2, "low"] == b.loc[2, "high"] == 2.0


def test_one_run_has_no_band_and_the_band_is_reproducible():
    b = band(frame([[1.0], [2.0, 4.0]]), "v")
    assert np.isnan(b.loc[0, "low"]) and b.loc[0, "mean"] == 1.0
    again = band(frame([[1.0], [2.0, 4.0]]), "v")
    pd.testing.assert_frame_equal(b, again)


# -- the figures' layout: one group (bars) or row (curves) per context, legends beside the plots
# ----------------
LAB, SEARCH = "protocol=lab, protocol.arena_side=0.8", "protocol=search, protocol.arena_side=2.0"


def bar_table():
    rows = [
        ("team2", f"{m} [{c}]", mean)
        for c in (LAB, SEARCH)
        for m, mean in (("cne", 100.0), ("cone", 10.0), ("heuristic", 60.0 if c == LAB else 120.0))
    ]
    rows.append(("val3", f"cne [{LAB}]", 40.0))
    return pd.DataFrame([{"task_tag": t, "series": s, "mean": v, "sd": 1.0} for t, s, v in rows])


def test_bars_group_by_task_and_context_with_one_legend_entry_per_method_outside_the_axes():
    t = bar_table()
    fig = bar_figures.bars_figure(
        t,
        None,
        list(dict.fromkeys(t["series"])),
        "capture",
        "title",
        by="series",
        baselines=("heuristic", "random"),
    )
    ax = fig.axes[0]
    ticks = [x.get_text() for x in ax.get_xticklabels()]
    assert ticks == [
        "team2\nprotocol=lab\narena_side=0.8",
        "team2\nprotocol=search\narena_side=2.0",
        "val3\nprotocol=lab\narena_side=0.8",
    ]
    legend = ax.get_legend()
    assert [x.get_text() for x in legend.get_texts()] == ["heuristic team (mean)", "cne", "cone", "heuristic"]
    fig.canvas.draw()
    box, frame = legend.get_window_extent(), fig.bbox
    assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1
    assert not box.overlaps(ax.get_window_extent())  # beside the bars, never over them
    lines = [c for c in ax.collections if c.get_linestyle()[0][1]]  # the dashed heuristic means
    segments = [seg for c in lines for seg in c.get_segments()]
    # each across its own group, at its own mean
    assert sorted((round(s[0][0], 2), round(s[1][0], 2), s[0][1]) for s in segments) == [
        (-0.45, 0.45, 60.0),
        (0.55, 1.45, 120.0),
    ]
    bar_figures.plt.close(fig)


def test_bar_groups_captions_of_method_parameters_do_not_run_into_each_other():
    # the credit campaign's Fig. 14: `method.params.credit=participations` under three bars ran into its
    # neighbour's caption
    rows = [("team2", "cne", 100.0), ("team2", "heuristic", 60.0), ("team2", "random", 0.0)] + [
        ("team2", f"{m} [method.params.credit={c}]", 40.0)
        for c in ("focal", "participations")
        for m in ("ccga", "mesp", "cone")
    ]
    t = pd.DataFrame([{"task_tag": a, "series": b, "mean": v, "sd": 1.0} for a, b, v in rows])
    fig = bar_figures.bars_figure(
        t, None, list(t["series"]), "capture", "title", by="series", baselines=("heuristic", "random")
    )
    ax = fig.axes[0]
    fig.canvas.draw()
    labels = ax.get_xticklabels()
    assert [x.get_text() for x in labels][1:] == ["team2\ncredit=focal", "team2\ncredit=participations"]
    boxes = [x.get_window_extent() for x in labels]
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1 :])
    bar_figures.plt.close(fig)


def test_learning_curves_draw_a_row_per_context_with_plain_method_names(monkeypatch, tmp_path):
    made = []
    monkeypatch.setattr(generation_figures, "save", lambda fig, path: made.append(fig) or path)
    gens = pd.DataFrame(
        [
            {
                "series": f"{m} [{c}]",
                "seed": s,
                "generation": g,
                "best_fitness": 1.0 + g,
                "max_capture_fitness": 0.0,
                "mean_capture_fitness": 0.0,
            }
            for m in ("cne", "cone")
            for c in (LAB, SEARCH)
            for s in (0, 1)
            for g in range(3)
        ]
    )
    generation_figures.learning_curves(
        gens, tmp_path / "c.png", list(dict.fromkeys(gens["series"])), "team2", by="series"
    )
    axes = made[0].axes
    assert len(axes) == 2 * len(generation_figures.CURVES)
    assert [axes[0].get_title(loc="left"), axes[3].get_title(loc="left")] == [
        "protocol=lab, arena_side=0.8",
        "protocol=search, arena_side=2.0",
    ]
    for ax in axes:
        assert [line.get_label() for line in ax.lines] == ["cne (2 seeds)", "cone (2 seeds)"]
    generation_figures.plt.close(made[0])


def test_the_report_title_of_a_one_group_figure_is_not_cut_at_the_edges():
    t = bar_table()
    t = t[t["series"].str.endswith(f"[{LAB}]") & (t["task_tag"] == "team2")]
    title = (
        "Fig. 14-style: held-out capture fitness of each run's fittest team\n"
        "mean and sd over runs; * = significantly above every other (t-test, Bonferroni)"
    )
    fig = bar_figures.bars_figure(
        t, None, list(t["series"]), "capture", title, by="series", baselines=("heuristic", "random")
    )
    fig.canvas.draw()
    box = fig.axes[0].title.get_window_extent()
    assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1
    bar_figures.plt.close(fig)
