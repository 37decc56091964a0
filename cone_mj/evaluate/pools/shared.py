"""What every evaluation pool shares: how many worker processes a machine allows and with which BLAS threads,
how a batch is cut into chunks (alike in every pool, so results do not depend on the pool), the stats record
of a batch, and closing a pool as a context manager."""

from __future__ import annotations

import os

import numpy as np

MAX_WORKERS_PER_CORE = 4  # more processes than this per core only slow a run down (and exhaust memory)

BLAS_VARS = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)


def default_workers() -> int:
    """One worker per core this process may run on."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:  # not on Linux
        return max(os.cpu_count() or 1, 1)


def check_worker_count(n_workers: int) -> None:
    """Refuse more worker processes than MAX_WORKERS_PER_CORE per core of this machine (one line)."""
    cap = MAX_WORKERS_PER_CORE * default_workers()
    if n_workers > cap:
        raise ValueError(
            f"workers={n_workers!r} is not allowed: at most {cap} ({MAX_WORKERS_PER_CORE} per core on "
            f"this machine's {default_workers()}); null gives one per core"
        )


def chunk_bounds(n_teams: int, n_workers: int, chunks_per_worker: int) -> np.ndarray:
    """Contiguous chunk edges of a batch (shared by every pool, so all cut batches alike)."""
    n_chunks = max(1, min(n_teams, n_workers * chunks_per_worker))
    return np.linspace(0, n_teams, n_chunks + 1).astype(int)


def batch_stats(n_teams: int, seconds: float) -> dict:
    """The `last_stats` record of one evaluated batch."""
    return {
        "evaluations": n_teams,
        "seconds": seconds,
        "evals_per_second": n_teams / seconds if seconds > 0 else float("nan"),
    }


class Closing:
    """Context manager and finaliser for pools: `with Pool(...) as pool:` closes it."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass
