"""The run directory, below both the runner (experiment/) and the read side (analysis/): the files a run writes
(each whole or not at all), how they are read back, and what a run's config means (its evaluator and method).

- `files`: names, atomic writes, reserving and cleaning directories; `lockfile`: one process per directory;
  `config`: config.yaml (and the migration of an earlier version's keys); `provenance`: versions.json (which
  code made the run); `checkpoint`, `metrics`, `best_team`: their files; `heldout`: the held-out test's seeds;
  `settings`: a config's `Setup` (evaluator factory, method), `memory`: whether its sizes fit this machine.

The directory's own API (names, atomic_write, lock, config and versions files) is importable from here.
"""

from __future__ import annotations

from cone_mj.rundir.config import migrate, read_config, task_tag, write_config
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
)  # fmt: skip
from cone_mj.rundir.lockfile import Busy, acquire, lock, release, release_all
from cone_mj.rundir.provenance import version_changes, write_versions

__all__ = [
    "BEST_TEAM", "CHECKPOINT", "CONFIG", "CURVES", "HYDRA_FILES", "LOCK", "METRICS", "RENDERED",
    "RUN_FILES", "STILL", "SUMMARY", "TMP_SUFFIX", "VERSIONS", "VIDEO", "Busy", "acquire",
    "atomic_write", "forget_reservations", "fsync_dir", "holds_run", "lock", "migrate", "missing_parents", "only_hydra_files", "read_config",
    "register", "release", "release_all", "release_unused", "remove_empty", "remove_if_empty_run", "reserve",
    "stamp", "task_tag", "version_changes", "write_config", "write_versions",
]  # fmt: skip
