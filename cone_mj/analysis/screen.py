"""What a report leaves out, and says so: unreadable runs, finished runs missing a file, runs whose best team
is damaged, and a second run of the same method, task and seed in one data set (which would count twice in
every test)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from cone_mj.analysis.results import Runs
from cone_mj.core.checks import one_line
from cone_mj.rundir.files import BEST_TEAM, CONFIG, METRICS

# a finished run (it has summary.json) without one of these cannot be reported
REQUIRED = (CONFIG, METRICS)


def missing_files(runs: Runs) -> list[tuple[str, str]]:
    """(path, reason) for each complete run that lacks a required file."""
    out = []
    for path in runs.complete["path"]:
        lack = [f for f in REQUIRED if not (Path(path) / f).is_file()]
        if lack:
            out.append((path, f"it lacks {', '.join(lack)}"))
    return out


def unreadable_teams(runs: Runs) -> list[tuple[str, str]]:
    """(path, reason) for each run whose best_team.npz is there but is not a best team of that run (damaged, a
    foreign file, or a team of another shape): left out, as a damaged summary or metrics file is."""
    from cone_mj.analysis.video import load_best_team

    out = []
    for path in runs.runs["path"]:
        if (Path(path) / BEST_TEAM).is_file():
            try:
                load_best_team(path)
            except (OSError, ValueError) as e:  # LoadError is a ValueError
                out.append((path, one_line(e)))
    return out


def duplicates(runs: Runs, context: list[str]) -> list[tuple[str, str]]:
    """(path, reason) for every complete run after the first of its method, task, context and seed."""
    done = runs.complete
    keys = [k for k in ("method", "task_tag", *context, "seed") if k in done.columns]
    out = []
    for _, group in done.groupby(keys, sort=False, dropna=False):
        first = group.iloc[0]["path"]
        out += [(p, f"the same method, task and seed as {first}") for p in group["path"].iloc[1:]]
    return out


def without(runs: Runs, paths) -> Runs:
    """The runs with those run directories removed from every frame."""
    drop = set(paths)
    keep = {
        name: getattr(runs, name)[~getattr(runs, name)["path"].isin(drop)].reset_index(drop=True)
        for name in ("runs", "generations", "populations")
    }
    return dataclasses.replace(runs, **keep)


def left_out_lines(left: list[tuple[str, str]]) -> list[str]:
    """The report's block naming each run it left out and why (empty when none)."""
    if not left:
        return []
    return (
        ["**Left out of this report** (every table and figure below is of the other runs):\n"]
        + [f"- `{p}`: {why}\n" for p, why in left]
        + ["\n"]
    )


def behaviour_paths(runs: Runs) -> tuple[list[str], list[str]]:
    """(complete runs with a best team to replay, those without best_team.npz)."""
    paths = list(runs.complete["path"])
    has = [p for p in paths if (Path(p) / BEST_TEAM).is_file()]
    return has, [p for p in paths if p not in has]


__all__ = ["behaviour_paths", "duplicates", "left_out_lines", "missing_files", "unreadable_teams", "without"]
