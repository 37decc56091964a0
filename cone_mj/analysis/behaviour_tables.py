"""The report's behaviour tables: the role composition of the fittest teams per method (the paper's
specialization tables, Sect. 4.1-4.3) and the behavioural lesion of Sect. 4.8 (Table 4)."""

from __future__ import annotations

import pandas as pd

from cone_mj.analysis.lesion import lesion_table
from cone_mj.analysis.roles import ROLES, role_composition
from cone_mj.core.progress import bar


def roles_by_method(run_dirs) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per run and predator the role fractions over capture iterations, and their mean per method and task
    (each predator's dominant role counted too: how many predators specialize in each role)."""
    rows = pd.concat([role_composition(d) for d in bar(list(run_dirs), "roles")], ignore_index=True)
    wide = rows.pivot_table(index=["method", "task", "run", "predator"], columns="role", values="fraction",
                            aggfunc="first").reset_index()  # fmt: skip
    roles = [r for r in ROLES if r in wide]
    wide["dominant"] = wide[roles].idxmax(axis=1).where(wide[roles].sum(axis=1) > 0, "none")
    mean = wide.groupby(["method", "task"], sort=False)[roles].mean().reset_index()
    counts = wide.groupby(["method", "task"], sort=False)["dominant"].value_counts().unstack(fill_value=0)
    return wide, mean.merge(counts.add_prefix("n_").reset_index(), on=["method", "task"])


def lesion_by_method(run_dirs) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Table 4: each run's best team with its flanker and knocker behaviour lesioned, and the mean per method."""
    table = lesion_table(list(bar(list(run_dirs), "lesion")))
    mean = table.groupby(["method", "task"], sort=False)[["unlesioned", "lesioned", "percent", "switched"]]
    return table, mean.mean().reset_index()
