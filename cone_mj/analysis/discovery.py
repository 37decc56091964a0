"""Where the runs are: the run directories under a folder tree (through symlinked folders) or a glob, in
natural order; LoadError is the one-line failure of the whole read side."""

from __future__ import annotations

import glob
import os
import re
from pathlib import Path

from cone_mj.rundir.files import CONFIG, HYDRA_DIR, METRICS


class LoadError(ValueError):
    """A path that is not a readable cone_mj run (or holds none): a ValueError of one line naming it."""


def find_runs(path_or_glob: str | Path) -> list[Path]:
    """The run directories in a directory tree or a glob (a run directory itself gives one)."""
    text = str(path_or_glob)
    roots = [Path(p) for p in sorted(glob.glob(text))] if glob.has_magic(text) else [Path(text)]
    if not roots or not any(r.exists() for r in roots):
        raise LoadError(f"{text}: no such directory")
    found = []
    for root in roots:
        configs = [root / CONFIG] if (root / CONFIG).is_file() else _configs_under(root)
        for c in configs:
            d = c.parent
            if d.name == HYDRA_DIR or any(p.name == HYDRA_DIR for p in d.parents):
                continue
            if (d / HYDRA_DIR).is_dir() or (d / METRICS).is_file():
                found.append(d.absolute())
    if not found:
        raise LoadError(
            f"{text}: no cone_mj run directories in it (folders with config.yaml and metrics.csv)"
        )
    by_real = {}  # a run reached twice (a link and its target) counts once, under the first path found
    for d in sorted(found, key=natural):
        by_real.setdefault(d.resolve(), d)
    return list(by_real.values())


def _configs_under(root: Path) -> list[Path]:
    """Every config.yaml below root, through symlinked folders too (a comparison assembled from several
    sweeps by links), each real folder once so that a link loop ends."""
    seen, found = set(), []
    for here, dirs, files in os.walk(root, followlinks=True):
        real = os.path.realpath(here)
        if real in seen:
            dirs[:] = []
            continue
        seen.add(real)
        dirs.sort()
        if CONFIG in files:
            found.append(Path(here) / CONFIG)
    return sorted(found)


def natural(text) -> list:
    """Sort key that puts job 2 before job 10 and team2 before team10."""
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", str(text))]
