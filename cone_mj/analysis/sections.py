"""The report's tables as markdown sections: runs, the Sect. 4.5 statistics (with the baselines), idle
exclusion, CONE's regulation, roles and lesion; and the keys that split the runs into data sets."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from cone_mj.analysis import screen, stats
from cone_mj.analysis.baselines import BASELINES, baseline_tests
from cone_mj.analysis.discovery import natural
from cone_mj.analysis.identity import METHOD_PARAMS
from cone_mj.analysis.regulation_table import regulation_table
from cone_mj.analysis.results import Runs, everywhere, splits

FIG14 = ("cne", "ccga", "mesp", "cone")  # Sect. 4.5; methods not named here join this family
FIG15 = ("cone", "cone-1", "cone-2", "cone-3", "cone-4")  # Sect. 4.6
# keys that tell data sets apart besides the task and the method (a varying one splits every test)
CONTEXT = ("protocol", "physics", "prey", "approach_weight", "approach_rule", "idle_exclusion")
# keys that never change a result (how a run was executed or shown) or name what the tables group by anyway;
# and task.<selector>, eval.*, render.*; a preset (experiment) sets only the axes of a sweep
_NOT_CONTEXT = {
    "method",
    "seed",
    "task",
    "workers",
    "eval",
    "experiment",
    "render",
    "resume",
    "allow_version_change",
}
_NOT_CONTEXT_PREFIXES = ("eval.", "render.", "hydra.")
VALUE_NAMES = {
    "test_capture_fitness": "held-out capture fitness of the run's best team (summary.json test)",
    "best_fitness": "best fitness of the run (the fitness that was selected on)",
}


# -- markdown -------------------------------------------------------------------------------------------
def _cell(v) -> str:
    if v is None or (isinstance(v, float) and v != v):
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v).replace("|", "\\|")


def table(frame: pd.DataFrame, columns: list[str] | None = None) -> str:
    """A markdown table of `frame` (floats to 4 significant digits, booleans yes/no, NaN empty)."""
    columns = list(frame.columns) if columns is None else [c for c in columns if c in frame.columns]
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += [
        "| " + " | ".join(_cell(v) for v in row) + " |" for row in frame[columns].itertuples(index=False)
    ]
    return "\n".join(lines) + "\n"


# -- what the runs hold -----------------------------------------------------------------------------------
def context_keys(runs: Runs) -> list[str]:
    """The keys besides task and method whose values differ between the runs (each splits the data sets)."""
    from cone_mj.tasks.registry import selectors

    not_context = _NOT_CONTEXT | {f"task.{s}" for s in selectors()}
    keys = list(CONTEXT) + [
        k
        for k in runs.overrides
        if k not in CONTEXT and k not in not_context and not k.startswith(_NOT_CONTEXT_PREFIXES)
    ]
    frame = runs.runs
    return [k for k in keys if k in frame and splits(frame, k)]


def families(methods: list[str]) -> list[tuple[str, list[str]]]:
    """The method families compared among themselves: Fig. 14 (the four methods) and Fig. 15 (the
    ablations)."""
    out = []
    main = [m for m in FIG14 if m in methods] + [m for m in methods if m not in FIG14 + FIG15]
    ablations = [m for m in FIG15 if m in methods]
    if main:
        out.append(("fig14", main))
    if len(ablations) > 1 or (ablations and ablations != ["cone"]):
        out.append(("fig15", ablations))
    return out


# -- sections -------------------------------------------------------------------------------------------
def runs_section(runs: Runs) -> list[str]:
    cols = [
        "run",
        "method",
        "task_tag",
        "seed",
        *context_keys(runs),
        "complete",
        "generations_done",
        "best_fitness",
        "test_fitness",
        "test_capture_fitness",
        "test_lifetimes_with_capture",
        "wall_seconds",
    ]
    out = ["## Runs\n\n", table(runs.runs, cols)]
    if not runs.incomplete.empty:
        out += ["\n**Incomplete runs** (no summary.json; listed here, left out of every test):\n"]
        out += [
            f"- `{r.path}` ({r.generations_done} of {r.generations} generations)\n"
            for r in runs.incomplete.itertuples()
        ]
    return out


def tests_of(
    runs: pd.DataFrame,
    family: list[str],
    context: list[str],
    value: str,
    group: str = "method",
    within: list[str] | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """describe + pairwise tests of `value` among the runs of `family`, per task and context."""
    within = ["task_tag", *context] if within is None else within
    data = everywhere(runs[runs["method"].isin(family)], [k for k in within if k.startswith(METHOD_PARAMS)])
    described = stats.describe(data, value, [*within, group] if group not in within else within)
    if group == "method":  # keep describe's natural order of the data sets, methods in the family's order
        rank = described["method"].map(family.index)
        described = described.iloc[
            sorted(
                range(len(described)),
                key=lambda i: ([natural(v) for v in described.iloc[i][within]], rank.iloc[i]),
            )
        ].reset_index(drop=True)
    pairs = stats.compare(
        data, value, group=group, within=within, order=family if group == "method" else None
    )
    return described, pairs


def stats_section(runs: Runs, context: list[str]) -> tuple[list[str], dict]:
    lines, csvs = (
        [
            "## Statistics (Sect. 4.5)\n\n",
            "Per team type (task) and method the fittest team of each complete run; mean and sd over runs; "
            "the interquartile mean with its 95 % stratified bootstrap interval (`iqm`, `iqm_low`, "
            "`iqm_high`); "
            "Shapiro-Wilk normality (`normal`: p >= 0.05) and the paper's KS test against a normal with the "
            "set's own mean and sd (`ks_*`, lenient). Between every pair of methods present, at 0.05 / the "
            "number of pairs (Bonferroni, `threshold`): `test`, `p`, `significant` decide (Welch's t, or the "
            "paired t over shared seeds for runs paired by construction, `pairing`); `t`, `t_p`, "
            "`t_significant` are the paper's Student t; Mann-Whitney U, exact without ties and a permutation "
            "test with ties (`u_rule`); Cohen's d (a - b over the pooled sd); P(a > b) with its 95 % "
            "bootstrap "
            'interval (`p_improvement*`). The rules: docs/experiments.md, "Statistics".\n',
        ],
        {},
    )
    methods = list(dict.fromkeys(runs.complete["method"]))
    present = [b for b in BASELINES if b in methods]
    for name, family in families([m for m in methods if m not in BASELINES]):
        for value in stats.VALUES:
            if value not in runs.runs:
                continue
            shown = family + (present if name == "fig14" else [])
            described = tests_of(runs.runs, shown, context, value)[0]
            pairs = tests_of(runs.runs, family, context, value)[1]
            csvs[f"stats_{name}_{value}.csv"], csvs[f"tests_{name}_{value}.csv"] = described, pairs
            lines += [
                f"\n### {name}: {', '.join(shown)}; {VALUE_NAMES.get(value, value)}\n\n",
                table(described),
            ]
            if not pairs.empty:
                lines += ["\n", table(pairs)]
            else:
                lines += ["\n(no pair of methods with complete runs to compare)\n"]
            against = (
                baseline_tests(runs.runs, family, value, ["task_tag", *context]) if shown != family else None
            )
            if against is not None and not against.empty:
                csvs[f"baseline_tests_{name}_{value}.csv"] = against
                lines += [
                    "\nEach method against the baselines (Bonferroni over these comparisons):\n\n",
                    table(against),
                ]
    return lines, csvs


def idle_section(runs: Runs, context: list[str]) -> tuple[list[str], dict]:
    """Sect. 4.7: the same methods with idle exclusion on and off, when both are present."""
    done = runs.complete
    if "idle_exclusion" not in done or done["idle_exclusion"].nunique() < 2:
        return [], {}
    lines = [
        "## Idle exclusion (Sect. 4.7)\n\n",
        "Per task and method, the fittest teams of runs with idle exclusion off (a) and on (b); `change` is "
        "(on - off) / off. One comparison per data set, so the threshold is 0.05. The paper found the "
        "fittest teams 46 % (CCGA), 53 % (MESP) and 60 % (CONE) lower with idle exclusion.\n",
    ]
    others = [c for c in context if c != "idle_exclusion"]
    csvs = {}
    for value in stats.VALUES:
        if value not in runs.runs:
            continue
        methods = list(dict.fromkeys(done["method"]))
        _, pairs = tests_of(
            runs.runs, methods, others, value, group="idle_exclusion", within=["task_tag", "method", *others]
        )
        if pairs.empty:
            continue
        flip = pairs["a"].astype(bool)  # order as off (a), on (b)
        for x, y in (("a", "b"), ("n_a", "n_b"), ("mean_a", "mean_b")):
            pairs.loc[flip, [x, y]] = pairs.loc[flip, [y, x]].to_numpy()
        pairs.loc[flip, ["t", "cohens_d"]] = -pairs.loc[flip, ["t", "cohens_d"]]
        pairs.insert(
            pairs.columns.get_loc("mean_b") + 1,
            "change",
            (pairs["mean_b"] - pairs["mean_a"]) / pairs["mean_a"].where(pairs["mean_a"] != 0),
        )
        csvs[f"idle_{value}.csv"] = pairs
        lines += [f"\n### {VALUE_NAMES.get(value, value)}\n\n", table(pairs)]
    return lines, csvs


def regulation_section(runs: Runs, context: list[str]) -> tuple[list[str], dict]:
    """Sect. 3.2's regulation as it ran: how often CONE's GDM and SDM let populations recombine."""
    frame = regulation_table(runs, ("task_tag", *context))
    if frame.empty:
        return [], {}
    return [
        "## CONE's regulation (Sect. 3.2)\n\n",
        "Per run of the CONE family (metrics.csv): GST and SST at the first and last generation; generations "
        "in "
        "which the SDM let at least one population pair through (`generations_with_pairs`) and in which two "
        "populations recombined (the GDM found sub-populations closer than GST); recombinations in all; the "
        "smallest genotype distance between candidate sub-populations (`gdm_min`: over the run, and the "
        "median "
        "of the per-generation minimum); the floor those distances cannot go below (`floor_first`, "
        "`floor_last`: the "
        "smallest distance of any sub-population pair, candidate or not) and the generations whose GST lay "
        "above "
        "it (`generations_gst_above_floor`: only then can the GDM let a pair through; empty for runs "
        "recorded "
        "before the floor was); the best team's held-out capture fitness.\n\n",
        table(frame, [c for c in frame.columns if c != "path"]),
    ], {"regulation.csv": frame}


def behaviour_section(runs: Runs, context: list[str]) -> tuple[list[str], dict]:
    """Roles of the fittest teams and the Sect. 4.8 lesion, replayed on each complete run's held-out
    lifetimes."""
    from cone_mj.analysis.behaviour_tables import lesion_by_method, roles_by_method

    paths, without_team = screen.behaviour_paths(runs)
    if not paths:
        return [], {}
    done = runs.complete.set_index("path")
    keys = ["task_tag", *context]  # a data set's columns: its team type, protocol and settings
    labels = {p: {k: done.at[p, k] for k in keys} for p in paths}
    per_predator, roles = roles_by_method(paths, labels)
    per_run, lesion = lesion_by_method(paths, labels)
    lines = [
        "## Roles of the fittest teams (Sects. 4.1-4.3)\n\n",
        "Each complete run's best team replayed on its 10 held-out lifetimes; the fraction of the capture "
        "iterations (captured, the 20 before a capture, or two predators within 0.12 m of the prey) each "
        "predator spent in each role (docs/behaviour.md), averaged per method and data set; `n_<role>`: "
        "predators whose "
        "most frequent role it is.\n\n",
        table(roles),
        "\n## Behavioural lesion (Sect. 4.8, Table 4)\n\n",
        "The same teams with every predator's flanker and knocker behaviour replaced by the heuristic "
        "controller while it is detected; capture fitness lesioned as a percentage of unlesioned (NaN when "
        "the unlesioned team never captures); `switched`: the share of predator-iterations the heuristic "
        "drove.\n\n",
        table(lesion),
    ]
    if without_team:
        lines += [
            "\nLeft out of the role and lesion tables (no best_team.npz to replay): "
            + ", ".join(f"`{Path(p).name}`" for p in without_team)
            + "\n"
        ]
    return lines, {
        "roles.csv": per_predator,
        "roles_by_method.csv": roles,
        "lesion.csv": per_run,
        "lesion_by_method.csv": lesion,
    }
