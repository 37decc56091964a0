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
    """Write the method's run-best team so far (fitness NaN while there is none) with the run's method, task
    and seed (`setup`: its Setup or Plan), whole or not at all."""
    st = method.state
    write_team(run_dir, setup, method.params, st.run_best_team, st.run_best_fitness, st.run_best_generation)


def write_team(run_dir: Path, setup, p, team, fitness, generation: int, method: str | None = None) -> None:
    """Write `team` as the run's best (fitness None: NaN) with the run's method (or `method`, an outside
    algorithm's name), task and seed and the genome layout of the Params `p`, whole or not at all."""
    buf = io.BytesIO()
    np.savez(
        buf,
        team=np.asarray(team, dtype=float),
        fitness=np.float64(np.nan if fitness is None else fitness),
        generation=np.int64(generation),
        method=np.array(setup.method if method is None else method),
        task=np.array(setup.task.name),
        seed=np.int64(setup.seed),
        hidden_units=np.int64(p.hidden_units),
        neuron_genes=np.int64(p.neuron_genes),
    )
    atomic_write(Path(run_dir) / BEST_TEAM, buf.getvalue())


_FIELDS = ("team", "fitness", "generation")  # what the read side needs of a best_team.npz
_ZIP = (b"PK\x03\x04", b"PK\x05\x06")  # the first bytes of a zip archive (an .npz), with members or empty
_HEADERS = {(1, 0): np.lib.format.read_array_header_1_0, (2, 0): np.lib.format.read_array_header_2_0}


def _check_members(path: Path) -> None:
    """ValueError unless the archive holds every field as a .npy array of plain numbers: no pickled objects
    (which cone_mj never writes and never loads) and nothing numpy would fall back to unpickling."""
    with zipfile.ZipFile(path) as zf:
        names = set(zf.namelist())
        lack = [k for k in _FIELDS if f"{k}.npy" not in names]
        if lack:
            raise ValueError(f"it holds no {', '.join(lack)} (an .npz of other arrays, not a best team)")
        for key in _FIELDS:
            with zf.open(f"{key}.npy") as member:
                try:
                    header = _HEADERS.get(np.lib.format.read_magic(member))
                    dtype = None if header is None else header(member)[2]
                except ValueError:
                    raise ValueError(f"its {key} entry is not a .npy array") from None
            if dtype is not None and dtype.hasobject:
                raise ValueError(
                    f"its {key} entry holds Python objects (pickled data), which a best team never does"
                )


def read_best_team(run_dir: Path) -> tuple[np.ndarray, float, int]:
    """(team, fitness, generation) of a run's best_team.npz; OSError when it cannot be read, ValueError (one
    line saying what is wrong, without the file's name) when it is not a best team: empty, not an .npz
    archive, cut short, lacking a field, or holding anything but numbers there. Nothing in it is ever
    unpickled."""
    path = Path(run_dir) / BEST_TEAM
    with open(path, "rb") as f:
        head = f.read(4)
    if not head:
        raise ValueError("it is empty")
    if head not in _ZIP:  # numpy would try to unpickle it (and say so)
        raise ValueError(f"it is not an .npz archive (it starts with {head!r}, a zip archive with b'PK')")
    try:
        _check_members(path)
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in _FIELDS}
    except (zipfile.BadZipFile, EOFError, zlib.error) as e:
        raise ValueError(f"not a complete .npz (cut short or damaged: {e})") from None
    try:
        team = np.array(arrays["team"], dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"its team entry is not numbers (dtype {arrays['team'].dtype})") from None
    values = []
    for key, kind in (("fitness", float), ("generation", int)):
        a = arrays[key]
        if a.size != 1 or not (np.issubdtype(a.dtype, np.number) or a.dtype == bool):
            raise ValueError(f"its {key} entry is not one number (shape {a.shape}, dtype {a.dtype})")
        values.append(kind(a.reshape(())))
    return team, values[0], values[1]
