"""CONE's regulation as a run went (Sect. 3.2): per run of the CONE family, how often the GDM and SDM let
populations recombine, from the generations frame."""

from __future__ import annotations

import pandas as pd

from cone_mj.analysis.results import Runs

REGULATION = ("gst", "sst", "n_candidate_pairs", "n_between_recombinations", "gdm_min")


def floor_columns(g: pd.DataFrame) -> dict:
    """The distance floor (gdm_floor: the smallest distance of any sub-population pair, recorded since issue
    37) at the first and last generation, and the generations whose GST lay above it (the GDM could let a pair
    through); NaN for runs recorded before it."""
    if "gdm_floor" not in g or g["gdm_floor"].isna().all():
        return {
            "floor_first": float("nan"),
            "floor_last": float("nan"),
            "generations_gst_above_floor": float("nan"),
        }
    return {
        "floor_first": g["gdm_floor"].iloc[0],
        "floor_last": g["gdm_floor"].iloc[-1],
        "generations_gst_above_floor": int((g["gst"] > g["gdm_floor"]).sum()),
    }


def regulation_table(runs: Runs, keys: tuple[str, ...] = ()) -> pd.DataFrame:
    """Per run of the CONE family: its GST and SST at the first and last generation, the generations in which
    the SDM let a population pair through and in which populations recombined, and the genotype distances.
    Runs are told apart by directory, kept as `path` (two experiments' cone_team2_seed0 are two rows); `keys`:
    the data-set columns to show (e.g. task_tag, protocol)."""
    gens = runs.generations
    if not set(REGULATION) <= set(gens) or gens["gst"].isna().all():
        return pd.DataFrame()
    rows = []
    for path, g in gens[gens["gst"].notna()].groupby("path", sort=False):  # only CONE has a GST
        g = g.sort_values("generation")
        info = runs.runs.loc[runs.runs["path"] == path].iloc[0]
        rows.append(
            {
                "run": info["run"],
                "path": path,
                "method": info["method"],
                **{k: info.get(k) for k in keys},
                "seed": info["seed"],
                "generations": len(g),
                "gst_first": g["gst"].iloc[0],
                "gst_last": g["gst"].iloc[-1],
                "sst_first": g["sst"].iloc[0],
                "sst_last": g["sst"].iloc[-1],
                "generations_with_pairs": int((g["n_candidate_pairs"] > 0).sum()),
                "generations_recombining": int((g["n_between_recombinations"] > 0).sum()),
                "recombinations": int(g["n_between_recombinations"].sum()),
                "gdm_min": g["gdm_min"].min(),
                "gdm_min_median": g["gdm_min"].median(),
                **floor_columns(g),
                "test_capture_fitness": info.get("test_capture_fitness"),
            }
        )
    return pd.DataFrame(rows)
