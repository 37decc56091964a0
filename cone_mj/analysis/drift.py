"""Version drift between the runs of one report: which runs used other mujoco, dm_control, numpy or cone_mj,
or ran where numpy dispatches other SIMD kernels.

Physics and numerics depend on these versions (docs/reproducibility.md), so a comparison across them is
flagged above the report's tables rather than left to the reader to find in runs.csv.
"""

from __future__ import annotations

import pandas as pd

# numpy_simd: numpy's kernels for the CPU
PACKAGES = (
    "mujoco",
    "dm_control",
    "numpy",
    "cone_mj",
    "numpy_simd",
)


def version_drift(runs: pd.DataFrame) -> list[tuple[str, dict[str, list[str]]]]:
    """(package, {version: [runs]}) for each package whose recorded version differs between runs.

    A run that recorded no version (written before versions.json) counts as 'unrecorded'.
    """
    out = []
    for name in PACKAGES:
        col = f"versions_{name}"
        if col not in runs.columns or runs.empty:
            continue
        values = runs[col].map(lambda v: "unrecorded" if pd.isna(v) else str(v))
        if values.nunique() > 1:
            out.append(
                (name, {v: runs.loc[values == v, "run"].astype(str).tolist() for v in dict.fromkeys(values)})
            )
    return out


def _names(runs: list[str], limit: int = 6) -> str:
    shown = ", ".join(f"`{r}`" for r in runs[:limit])
    return shown + (f" and {len(runs) - limit} more" if len(runs) > limit else "")


def drift_lines(runs: pd.DataFrame) -> list[str]:
    """The report's warning block (markdown), empty when every run used the same versions."""
    found = version_drift(runs)
    if not found:
        return []
    lines = [
        "**Version drift.** These runs did not all use the same versions; numbers made under different "
        "mujoco or numpy versions, or numpy SIMD kernels (`numpy_simd`, chosen by CPU), can differ for that "
        "reason alone (docs/reproducibility.md):\n"
    ]
    for name, groups in found:
        parts = "; ".join(
            f"{v}: {len(rs)} run{'s' * (len(rs) != 1)} ({_names(rs)})" for v, rs in groups.items()
        )
        lines.append(f"- {name}: {parts}\n")
    return lines + ["\n"]


def drift_summary(runs: pd.DataFrame) -> str | None:
    """One line for the terminal, or None."""
    found = version_drift(runs)
    if not found:
        return None
    return "version drift: " + "; ".join(
        f"{name} " + " vs ".join(f"{v} ({len(rs)} runs)" for v, rs in g.items()) for name, g in found
    )
