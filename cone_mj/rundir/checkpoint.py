"""Checkpoints without pickle: `checkpoint/state.npz` (arrays) + `checkpoint/state.json` (everything else).

`Method.state_dict()` splits into numpy arrays (populations, fitness,
histories, ...) and JSON values (parameters, thresholds, the Generator state
as JSON text); the runner adds its own fields (generation, metrics rows,
elapsed time, the config fingerprint). Writing is a small commit protocol so
that a SIGKILL at any instant leaves a loadable checkpoint:

1. the arrays go to `state.next.npz` (whole, fsync: `files.atomic_write`, as every file of a run);
2. `state.json`, naming the sha256 of those arrays, replaces the old one
   atomically (tmp file + os.replace): this is the commit;
3. `state.next.npz` is renamed to `state.npz`.

A reader that finds `state.json` pointing at `state.next.npz` (killed between
2 and 3) finishes step 3. `state.json` carries the sha256 of its own content
too, so a hand edit (an RNG state, a threshold) is refused rather than
silently changing the resumed run. Anything else that does not match is
reported as a damaged checkpoint, a file of another format as a foreign one.
A write that fails (a full disk) or is interrupted (SIGINT, SIGTERM) before the
commit removes its partial files and leaves the previous checkpoint as it was;
one interrupted after it keeps the new one: always the old or the new, never neither.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import os
from pathlib import Path

import numpy as np

from cone_mj.core.checks import one_line
from cone_mj.rundir.files import atomic_write, fsync_dir

FORMAT = "cone_mj-checkpoint"
VERSION = 2  # 2: state.json carries its own sha256
READS = (1, 2)
BODY_KEYS = ("format", "version", "arrays_sha256", "arrays", "state", "runner")
STATE_JSON, STATE_NPZ, NEXT_NPZ = "state.json", "state.npz", "state.next.npz"


class CheckpointError(ValueError):
    """A checkpoint that is damaged or belongs to another run (one-line message)."""


def _plain(value):
    """JSON-able copy of a state value (numpy scalars -> Python scalars, tuples -> lists)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _doc_sha256(doc: dict) -> str:
    """The checksum of state.json's content: its body keys as canonical JSON."""
    body = {k: doc.get(k) for k in BODY_KEYS}
    return _sha256(json.dumps(body, sort_keys=True, allow_nan=True, separators=(",", ":")).encode())


def save(folder: str | Path, state: dict, runner: dict) -> None:
    """Write a method `state_dict()` and the runner's fields as one checkpoint (see the module docstring)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    arrays = {k: v for k, v in state.items() if isinstance(v, np.ndarray)}
    values = {k: _plain(v) for k, v in state.items() if not isinstance(v, np.ndarray)}
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    data = buf.getvalue()
    doc = {
        "format": FORMAT,
        "version": VERSION,
        "arrays_sha256": _sha256(data),
        "arrays": sorted(arrays),
        "state": values,
        "runner": _plain(runner),
    }
    doc["sha256"] = _doc_sha256(doc)
    body = (json.dumps(doc, indent=1, allow_nan=True) + "\n").encode()
    try:
        atomic_write(folder / NEXT_NPZ, data)
        atomic_write(folder / STATE_JSON, body)
    # a full disk, an interrupt: the previous checkpoint stands, without the partial arrays
    except BaseException:
        # raised after the commit (in its directory fsync): the arrays it names stay
        if not _committed(folder, body):
            (folder / NEXT_NPZ).unlink(missing_ok=True)
        raise
    os.replace(folder / NEXT_NPZ, folder / STATE_NPZ)
    fsync_dir(folder)


def _committed(folder: Path, body: bytes) -> bool:
    """True when `state.json` already is `body` (the commit happened); when it cannot be told, True (keep the
    arrays)."""
    try:
        return (folder / STATE_JSON).read_bytes() == body
    except FileNotFoundError:
        return False
    except OSError:
        return True


def exists(folder: str | Path) -> bool:
    return (Path(folder) / STATE_JSON).is_file()


def load(folder: str | Path) -> tuple[dict, dict] | None:
    """(state_dict, runner fields) of the checkpoint in `folder`; None when there is none yet.

    Raises CheckpointError (one line) when the files are damaged or not a cone_mj checkpoint.
    """
    folder = Path(folder)
    where = str(folder)
    if not (folder / STATE_JSON).is_file():
        return None
    try:
        doc = json.loads((folder / STATE_JSON).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise CheckpointError(f"checkpoint {where}/{STATE_JSON} is damaged: {one_line(e)}") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {where}/{STATE_JSON} is not a cone_mj checkpoint (foreign file)")
    if doc.get("version") not in READS:
        raise CheckpointError(
            f"checkpoint {where} has format version {doc.get('version')!r}; this cone_mj reads versions "
            f"{READS}"
        )
    for key in ("arrays_sha256", "arrays", "state", "runner") + (("sha256",) if doc["version"] >= 2 else ()):
        if key not in doc:
            raise CheckpointError(f"checkpoint {where}/{STATE_JSON} is damaged: it has no {key!r}")
    if doc["version"] >= 2 and doc["sha256"] != _doc_sha256(doc):
        raise CheckpointError(
            f"checkpoint {where}/{STATE_JSON} was edited or damaged: its content does not match "
            "its sha256 (a resumed run would diverge); restore the file or start a new run"
        )
    data = None
    for name in (STATE_NPZ, NEXT_NPZ):
        path = folder / name
        if path.is_file():
            candidate = path.read_bytes()
            if _sha256(candidate) == doc["arrays_sha256"]:
                data = candidate
                if name == NEXT_NPZ:  # killed between the commit and the rename: finish it
                    os.replace(path, folder / STATE_NPZ)
                break
    if data is None:
        raise CheckpointError(
            f"checkpoint {where} is damaged: {STATE_NPZ} does not match {STATE_JSON} (sha256 differs or file "
            "missing)"
        )
    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as f:
            arrays = {k: f[k] for k in f.files}
    except Exception as e:  # a zip that passed the hash but does not load
        raise CheckpointError(f"checkpoint {where}/{STATE_NPZ} is damaged: {e}") from None
    if sorted(arrays) != sorted(doc["arrays"]):
        raise CheckpointError(
            f"checkpoint {where} is damaged: its arrays are {sorted(arrays)}, expected {doc['arrays']}"
        )
    state = {**doc["state"], **arrays}
    return state, doc["runner"]


def same(a, b) -> bool:
    """Config equality that treats NaN as equal to NaN and ints as equal to equal floats."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def first_difference(a, b, prefix: str = "") -> str | None:
    """Dotted key of the first difference between two nested configs (None when they agree)."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            key = f"{prefix}.{k}" if prefix else str(k)
            if k not in a or k not in b:
                return key
            found = first_difference(a[k], b[k], key)
            if found:
                return found
        return None
    return None if same(a, b) else (prefix or "<root>")
