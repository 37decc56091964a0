"""The report's behaviour tables: the role composition of the fittest teams per method (the paper's
specialization tables, Sect. 4.1-4.3) and the behavioural lesion of Sect. 4.8 (Table 4).

Rows are keyed by run directory, not run name: two experiments' `cone_team2_seed0` are two runs. With
`labels` (run directory -> its data set's columns, e.g. task_tag and protocol), the means are per method and
data set, so runs of another team type, protocol or generation count are not pooled."""

from __future__ import annotations

import pandas as pd

from cone_mj.analysis.lesion import lesion_table
from cone_mj.analysis.roles import ROLES, role_composition
from cone_mj.core.progress import bar


def _labelled(frame: pd.DataFrame, labels: dict[str, dict] | None) -> tuple[pd.DataFrame, list[str]]:
    """The frame with each run's data-set columns after `method`, and the keys its means group by."""
    if not labels:
        return frame, ["method", "task"]
    cols = list(dict.fromkeys(k for v in labels.values() for k in v))
    at = list(frame.columns).index("method") + 1
    for i, c in enumerate(cols):
        frame.insert(at + i, c, frame["path"].map(lambda p, c=c: labels.get(p, {}).get(c)))
    return frame, ["method", *cols]


def roles_by_method(run_dirs, labels: dict[str, dict] | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per run and predator the role fractions over capture iterations, and their mean per method and task (or
    data set, with labels; each predator's dominant role counted too: how many predators specialize in
    each)."""
    dirs = list(run_dirs)
    rows = pd.concat([role_composition(d).assign(path=str(d)) for d in bar(dirs, "roles")], ignore_index=True)
    wide = rows.pivot_table(
        index=["method", "task", "run", "path", "predator"],
        columns="role",
        values="fraction",
        aggfunc="first",
    ).reset_index()
    wide.columns.name = None
    wide, keys = _labelled(wide, labels)
    roles = [r for r in ROLES if r in wide]
    wide["dominant"] = wide[roles].idxmax(axis=1).where(wide[roles].sum(axis=1) > 0, "none")
    groups = wide.groupby(keys, sort=False, dropna=False)
    mean, counts = groups[roles].mean().reset_index(), groups["dominant"].value_counts().unstack(fill_value=0)
    return wide, mean.merge(counts.add_prefix("n_").reset_index(), on=keys)


def lesion_by_method(run_dirs, labels: dict[str, dict] | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Table 4: each run's best team with its flanker and knocker behaviour lesioned, and the mean per method
    and task (or data set, with labels)."""
    dirs = list(run_dirs)
    table = lesion_table(list(bar(dirs, "lesion"))).assign(path=[str(d) for d in dirs])
    table, keys = _labelled(table, labels)
    mean = table.groupby(keys, sort=False, dropna=False)[["unlesioned", "lesioned", "percent", "switched"]]
    return table, mean.mean().reset_index()
