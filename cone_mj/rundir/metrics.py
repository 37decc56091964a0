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
        raise ValueError(
            f"generation record does not fit the metrics columns: missing {missing}, extra {extra}"
        )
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
        now) and may end in a half-written line (dropped). Anything else raises ValueError, before
        anything is written.
        """
        path = Path(path)
        text = path.read_text() if path.exists() else ""
        keep = text.rfind("\n") + 1  # a half line written when the run was killed goes
        lines = text[:keep].splitlines(keepends=True)
        if not lines:  # missing or emptied: only a first generation can be told again from the checkpoint
            if rows > 1:
                what = "empty" if path.exists() else "missing"
                raise ValueError(
                    f"{path} is {what} but the checkpoint has {rows} generations (foreign or damaged)"
                )
            made = cls.create(path, columns) if not path.exists() else cls._rewrite(path, columns)
        else:
            if lines[0] != header(columns):
                raise ValueError(f"{path} has other columns than the checkpoint (foreign or damaged file)")
            have = len(lines) - 1
            if have == rows:
                if rows and lines[-1] != last_row:
                    raise ValueError(
                        f"{path} ends in another row than the checkpoint's generation (foreign or damaged)"
                    )
            elif have != rows - 1:
                raise ValueError(
                    f"{path} has {have} generations but the checkpoint has {rows} (foreign or damaged)"
                )
            if keep < len(text):
                os.truncate(path, len(text[:keep].encode()))
            made = cls(path, columns, have)
        if made.rows == rows - 1:
            made.append(last_row)
        return made

    @classmethod
    def _rewrite(cls, path: Path, columns: list[str]) -> MetricsFile:
        """The header alone, written whole over an empty file."""
        atomic_write(path, header(columns).encode())
        return cls(path, columns, 0)


def read(path: str | Path) -> list[dict[str, str]]:
    """The rows of a metrics.csv as dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
