"""versions.json: the versions a run was started with (what core/versions.py reports), recorded when a run
starts and compared when it resumes."""

from __future__ import annotations

import json
from pathlib import Path

from cone_mj.core import versions
from cone_mj.rundir.files import VERSIONS, atomic_write


def write_versions(run_dir: Path, extra: tuple[str, ...] = ()) -> None:
    """Record this process's versions (and those of `extra` packages, e.g. eval=warp's) in a new run
    directory."""
    atomic_write(Path(run_dir) / VERSIONS, (json.dumps(versions.recorded(extra), indent=1) + "\n").encode())


def version_changes(run_dir: str | Path, only: tuple[str, ...] | None = None) -> list[str]:
    """'name recorded -> now' for each version (of `only`, default all) that differs from the run's
    versions.json (none when absent)."""
    try:
        recorded = json.loads((Path(run_dir) / VERSIONS).read_text())
    except (OSError, ValueError):
        return []
    if not isinstance(recorded, dict):
        return []
    if isinstance(recorded.get(versions.COMMIT), str):  # runs before 2026-12-24 marked uncommitted changes
        # docs/reproducibility.md
        recorded[versions.COMMIT] = recorded[versions.COMMIT].removesuffix("-dirty")
    # a key the run did not record (cone_mj_commit before 2026-12-15) is not a change
    now = versions.recorded()
    return [
        f"{k} {recorded[k]} -> {v}"
        for k, v in now.items()
        if k in recorded and recorded[k] != v and (only is None or k in only)
    ]
