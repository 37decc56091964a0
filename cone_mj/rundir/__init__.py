"""The run directory: the files a run writes (each whole or not at all) and how they are read back, knowing
nothing but core/, below both the runner (experiment/) and the read side (analysis/); what a run's config
means (its evaluator and method) is cone_mj.resolve.

- `files`: names, atomic writes, reserving and cleaning directories; `lockfile`: one process per directory;
  `config`: config.yaml; `provenance`: versions.json (which code made the run); `checkpoint`, `metrics`,
  `best_team`: their files.

The directory's own API (names, atomic_write, lock, config and versions files) is importable from here.
"""

from __future__ import annotations

from cone_mj.rundir.config_file import read_config, write_config
from cone_mj.rundir.files import (
    BEST_TEAM,
    CHECKPOINT,
    CONFIG,
    CURVES,
    HYDRA_FILES,
    LOCK,
    METRICS,
    RENDERED,
    RUN_FILES,
    STILL,
    SUMMARY,
    TMP_SUFFIX,
    VERSIONS,
    VIDEO,
    atomic_write,
    forget_reservations,
    fsync_dir,
    holds_run,
    missing_parents,
    only_hydra_files,
    register,
    release_unused,
    remove_empty,
    remove_if_empty_run,
    reserve,
    stamp,
)
from cone_mj.rundir.lockfile import Busy, acquire, lock, release, release_all
from cone_mj.rundir.provenance import version_changes, write_versions

__all__ = [
    "BEST_TEAM",
    "CHECKPOINT",
    "CONFIG",
    "CURVES",
    "HYDRA_FILES",
    "LOCK",
    "METRICS",
    "RENDERED",
    "RUN_FILES",
    "STILL",
    "SUMMARY",
    "TMP_SUFFIX",
    "VERSIONS",
    "VIDEO",
    "Busy",
    "acquire",
    "atomic_write",
    "forget_reservations",
    "fsync_dir",
    "holds_run",
    "lock",
    "missing_parents",
    "only_hydra_files",
    "read_config",
    "register",
    "release",
    "release_all",
    "release_unused",
    "remove_empty",
    "remove_if_empty_run",
    "reserve",
    "stamp",
    "version_changes",
    "write_config",
    "write_versions",
]
