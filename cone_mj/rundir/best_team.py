"""best_team.npz: the run's best team so far (no pickle), rewritten whole after every generation and read back
by the read side; the team with the method, task, seed and genome layout it was evolved with."""

from __future__ import annotations

import io
import zipfile
import zlib
from pathlib import Path

import numpy as np

from cone_mj.rundir.files import BEST_TEAM, atomic_write


def write_best_team(run_dir: Path, setup, method) -> None:
    """Write the method's run-best team so far (fitness NaN while there is none) with the run's method, task and
    seed (`setup`: its Setup or Plan), whole or not at all."""
    st, p = method.state, method.params
    buf = io.BytesIO()
    np.savez(
        buf,
        team=np.asarray(st.run_best_team, dtype=float),
        fitness=np.float64(np.nan if st.run_best_fitness is None else st.run_best_fitness),
        generation=np.int64(st.run_best_generation),
        method=np.array(setup.method), task=np.array(setup.task.name), seed=np.int64(setup.seed),
        hidden_units=np.int64(p.hidden_units), neuron_genes=np.int64(p.neuron_genes),
    )  # fmt: skip
    atomic_write(Path(run_dir) / BEST_TEAM, buf.getvalue())


def read_best_team(run_dir: Path) -> tuple[np.ndarray, float, int]:
    """(team, fitness, generation) of a run's best_team.npz; OSError, KeyError or ValueError when it is not one
    (a file cut short, e.g. by a full disk before writes were atomic, is a ValueError too)."""
    try:
        with np.load(Path(run_dir) / BEST_TEAM, allow_pickle=False) as z:
            return np.array(z["team"], dtype=np.float64), float(z["fitness"]), int(z["generation"])
    except (zipfile.BadZipFile, EOFError, zlib.error) as e:
        raise ValueError(f"not a complete .npz (cut short or damaged: {e})") from None
