"""metrics.csv: one row per generation, appended and flushed (fsync) as each generation ends.

The header is written whole (`files.atomic_write`); rows are appended by design: a run killed mid-append
leaves half a line, which a resume drops and rewrites from its checkpoint (`MetricsFile.reopen`) and the
read side skips, so every complete row stays readable.

Columns follow the trainer's per-generation record (docs/algorithms.md):
per-population lists become `pop<i>_<name>` columns, other lists (CONE's
`between_pairs`) a JSON cell; the runner adds `run_best_fitness` and
`elapsed`. Floats are written with repr, so a CSV value reads back as the
exact float. The wall-time columns (`WALL_COLUMNS`) differ between runs;
every other cell of a resumed run equals the uninterrupted run's.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

import numpy as np

from cone_mj.rundir.files import atomic_write

WALL_COLUMNS = ("eval_seconds", "evals_per_second", "seconds", "elapsed")


def _cell(value) -> str:
    if isinstance(value, np.generic):
        value = value.item()
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value, separators=(",", ":"))
    return str(value)


def flatten(record: dict, n_populations: int) -> dict:
    """A generation record as flat columns (per-population lists -> pop<i>_<name>)."""
    out = {}
    for key, value in record.items():
        if key.startswith("pop_") and isinstance(value, (list, tuple)) and len(value) == n_populations:
            for i, v in enumerate(value):
                out[f"pop{i}_{key[4:]}"] = v
        else:
            out[key] = value
    return out


def format_row(flat: dict, columns: list[str]) -> str:
    """One CSV line (with its newline) of the flat record in `columns` order."""
    missing = [c for c in columns if c not in flat]
    extra = [c for c in flat if c not in columns]
    if missing or extra:
        raise ValueError(f"generation record does not fit the metrics columns: missing {missing}, extra {extra}")
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(flat[c]) for c in columns])
    return buf.getvalue()


def header(columns: list[str]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(columns)
    return buf.getvalue()


class MetricsFile:
    """Append-only metrics.csv."""

    def __init__(self, path: str | Path, columns: list[str], rows: int):
        self.path, self.columns, self.rows = Path(path), list(columns), rows

    @classmethod
    def create(cls, path: str | Path, columns: list[str]) -> MetricsFile:
        path = Path(path)
        atomic_write(path, header(columns).encode(), exclusive=True)  # a new run never overwrites metrics
        return cls(path, columns, 0)

    def append(self, line: str) -> None:
        with open(self.path, "a") as f:
            f.write(line)
            f.flush()
            os.fsync(f.fileno())
        self.rows += 1

    @classmethod
    def reopen(cls, path: str | Path, columns: list[str], rows: int, last_row: str) -> MetricsFile:
        """Reopen after a kill: the checkpoint says `rows` rows exist, the last being `last_row`.

        The file may lag by that one row (killed between checkpoint and append; it is appended
        now) and may end in a half-written line (dropped). Anything else raises ValueError.
        """
        path = Path(path)
        if not path.exists():
            if rows > 1:
                raise ValueError(f"{path} is missing but the checkpoint has {rows} generations")
            made = cls.create(path, columns)
            if rows == 1:
                made.append(last_row)
            return made
        text = path.read_text()
        if text and not text.endswith("\n"):  # half a line written when the run was killed
            keep = text.rfind("\n") + 1
            os.truncate(path, len(text[:keep].encode()))
            text = text[:keep]
        lines = text.splitlines(keepends=True)
        if not lines:
            with open(path, "a") as f:
                f.write(header(columns))
            lines = [header(columns)]
        if lines[0] != header(columns):
            raise ValueError(f"{path} has other columns than the checkpoint (foreign or damaged file)")
        have = len(lines) - 1
        made = cls(path, columns, have)
        if have == rows:
            if rows and lines[-1] != last_row:
                raise ValueError(f"{path} ends in another row than the checkpoint's generation (foreign or damaged)")
        elif have == rows - 1:
            made.append(last_row)
        else:
            raise ValueError(f"{path} has {have} generations but the checkpoint has {rows} (foreign or damaged)")
        return made


def read(path: str | Path) -> list[dict[str, str]]:
    """The rows of a metrics.csv as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
