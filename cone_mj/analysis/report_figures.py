"""The report's Figures section: which figures each task and method family gets (learning curves,
composition, Fig. 14/15-style bars with the baselines), drawn into figures/ and embedded in report.md."""

from __future__ import annotations

from pathlib import Path

from cone_mj.analysis import bar_figures, generation_figures
from cone_mj.analysis.baselines import BASELINES
from cone_mj.analysis.results import Runs
from cone_mj.analysis.sections import FIG14, FIG15, families, tests_of
from cone_mj.analysis.series import name_of, series_of
from cone_mj.core.progress import bar


def figures_section(runs: Runs, figdir: Path, context: list[str], scored: Runs | None = None) -> list[str]:
    """Every figure of the report; markdown lines embedding them (`scored`: the runs with the baselines'
    rows)."""
    lines = ["## Figures\n"]
    done = (scored or runs).complete.copy()
    gens, pops = runs.generations.copy(), runs.populations.copy()
    for frame in (gens, pops, done):
        frame["series"] = series_of(frame, context)
    order = [m for m in FIG14 + FIG15 if m in set(runs.runs["method"])]
    order += [m for m in dict.fromkeys(runs.runs["method"]) if m not in order]
    order += [b for b in BASELINES if b not in order]
    series = sorted(set(gens["series"]) | set(done["series"]), key=lambda s: (order.index(name_of(s)), s))
    jobs = []
    for task in dict.fromkeys(runs.runs["task_tag"]):
        g, p = gens[gens["task_tag"] == task], pops[pops["task_tag"] == task]
        if not g.empty:
            jobs.append(
                (
                    f"learning curves, {task}",
                    f"curves_{task}.png",
                    lambda path, g=g, task=task: generation_figures.learning_curves(
                        g, path, series, task, by="series"
                    ),
                )
            )
        if not p.empty:
            jobs.append(
                (
                    f"S and behaviour labels of the populations' fittest controllers, {task}",
                    f"composition_{task}.png",
                    lambda path, p=p, task=task: generation_figures.composition(
                        p, path, series, task, by="series"
                    ),
                )
            )
    methods = list(dict.fromkeys(done["method"]))
    present = [b for b in BASELINES if b in methods]
    for name, family in families([m for m in methods if m not in BASELINES]):
        shown = family + (present if name == "fig14" else [])
        data = done[done["method"].isin(shown)]
        if "test_capture_fitness" not in data or data["test_capture_fitness"].isna().all():
            continue
        fam_series = [s for s in series if name_of(s) in shown]
        table_ = tests_of(data, shown, [], "test_capture_fitness", group="series", within=["task_tag"])[0]
        pairs = tests_of(
            data[data["method"].isin(family)],
            family,
            [],
            "test_capture_fitness",
            group="series",
            within=["task_tag"],
        )[1]
        paper = "Fig. 14" if name == "fig14" else "Fig. 15"
        title = (
            f"{paper}-style: held-out capture fitness of each run's fittest team\n"
            "mean and sd over runs; * = significantly above every other (t-test, Bonferroni)"
        )
        jobs.append(
            (
                f"{paper}-style bars ({', '.join(family)})",
                f"{name}.png",
                lambda path, t=table_, pr=pairs, s=fam_series, title=title: bar_figures.bars(
                    t,
                    pr,
                    s,
                    path,
                    "iterations immobilized per epoch",
                    title,
                    by="series",
                    baselines=BASELINES,
                ),
            )
        )
    for caption, filename, make in bar(jobs, "figures"):
        make(figdir / filename)
        lines += [f"\n**{caption}**\n\n![{caption}](figures/{filename})\n"]
    return lines
