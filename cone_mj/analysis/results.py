"""The read side of run directories: tidy pandas frames of runs, generations and populations (SPEC §9).

`load_runs(path_or_glob)` finds every run directory (a folder with config.yaml next to Hydra's
.hydra/, or any folder with config.yaml and metrics.csv) and returns `Runs` with three frames:
`runs` (one row per run: identity, summary.json flattened), `generations` (one row per run x
generation: metrics.csv without the per-population columns) and `populations` (one row per run x
generation x population: the `pop<i>_<name>` columns in long form). Every frame starts with the
identity columns (`ID_COLUMNS` plus the keys given on the command line). A run without summary.json
is loaded with `complete=False`. Anything that is not a run of this version raises `LoadError`
(one line naming the path). The columns are documented in docs/experiments.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from cone_mj.analysis import protocol_keys
from cone_mj.analysis.discovery import LoadError, find_runs
from cone_mj.analysis.identity import METHOD_PARAMS, RESULT_COLUMNS, method_param
from cone_mj.analysis.run_frames import config_value, read_run
from cone_mj.rundir.files import CONFIG

__all__ = ["LoadError", "Runs", "load_run", "everywhere", "load_runs", "splits"]

ID_COLUMNS = ("run", "sweep", *RESULT_COLUMNS, "complete", "path")


@dataclass
class Runs:
    """The tidy frames of a set of runs, as `load_runs` gives them (the columns: docs/experiments.md).

    Args:
        runs: one row per run: its identity (ID_COLUMNS, the override keys) and summary.json flattened.
        generations: one row per run and generation: metrics.csv without the per-population columns.
        populations: one row per run, generation and population: the `pop<i>_<name>` columns in long form.
        overrides: the keys given on the command line of any run (a column of every frame).
    """

    runs: pd.DataFrame
    generations: pd.DataFrame
    populations: pd.DataFrame
    overrides: list[str] = field(default_factory=list)  # keys given on the command line of any run

    @property
    def complete(self) -> pd.DataFrame:
        """The rows of `runs` whose run wrote summary.json (it ran to its end)."""
        return self.runs[self.runs["complete"]]

    @property
    def incomplete(self) -> pd.DataFrame:
        """The rows of `runs` without summary.json (stopped or still running)."""
        return self.runs[~self.runs["complete"]]

    @property
    def swept(self) -> list[str]:
        """The override keys whose value differs between runs: the axes of the sweep.

        A method parameter counts only where one method has two values (splits).
        """
        return [k for k in self.overrides if splits(self.runs, k)]


def _concat(frames: list[pd.DataFrame]) -> pd.DataFrame:
    frames = [f for f in frames if not f.empty] or frames[:1]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=list(ID_COLUMNS))


def load_runs(path_or_glob: str | Path, progress: bool = False, on_error=None) -> Runs:
    """Read every run directory under a directory (or a glob) as tidy frames.

    A run directory is a folder with config.yaml next to Hydra's .hydra/, or any folder with config.yaml and
    metrics.csv; a run without summary.json is read with `complete=False`.

    Args:
        path_or_glob: a sweep directory, a run directory, a folder tree of runs, or a glob.
        progress: show a progress bar while reading.
        on_error (Callable[[Path, str], None] | None): called with (run_dir, message) for a run that cannot
            be read, which is then left out; None: such a run raises LoadError.

    Returns:
        The runs, generations and populations frames.

    Raises:
        LoadError: no run directories there, or one that is not a readable run of this version (one line
            naming the path); with on_error, only when no run could be read.
    """
    dirs = find_runs(path_or_glob)
    if progress:
        from cone_mj.core.progress import bar

        dirs = bar(dirs, "loading runs")
    rows, gens, pops, keys, errors, configs = [], [], [], [], [], []
    for d in dirs:
        try:
            row, gen, pop, k, config = read_run(d)
        except LoadError as e:
            if on_error is None:
                raise
            errors.append(e)
            on_error(d, str(e))
            continue
        rows.append(row)
        gens.append(gen)
        pops.append(pop)
        configs.append(config)
        keys += [x for x in k if x not in keys]
    if not rows:  # nothing to report: the (first) reason is the one line
        raise (
            errors[0]
            if len(errors) == 1
            else LoadError(
                f"{path_or_glob}: none of its {len(errors)} runs could be read; the first: {errors[0]}"
            )
        )
    # e.g. protocol.generations, which config.yaml keeps
    settings = [protocol_keys.settings(c) for c in configs]
    keys += [k for k in protocol_keys.varying([r["protocol"] for r in rows], settings) if k not in keys]
    # a key another run was given: this run's config value; a method parameter: the value the run used (the
    # default where its config names none), None for a method without it
    for row, config in zip(rows, configs, strict=True):
        for k in keys:
            if k.startswith(METHOD_PARAMS):
                row[k] = method_param(config, k.removeprefix(METHOD_PARAMS))
            row.setdefault(k, config_value(config, k))
    runs = pd.DataFrame(rows)
    for k in keys:  # a key one run was given is a column of every frame
        if k not in runs.columns:
            runs[k] = None
    extra = [k for k in keys if k not in ID_COLUMNS]
    frames = []
    for parts in (gens, pops):
        frame = _concat(parts)
        for k in extra:  # the runs frame's value, also for a run that was not given the key
            frame[k] = frame["path"].map(runs.set_index("path")[k])
        frames.append(
            frame[
                list(ID_COLUMNS)
                + extra
                + [c for c in frame.columns if c not in ID_COLUMNS and c not in extra]
            ]
        )
    runs = runs[
        list(ID_COLUMNS) + extra + [c for c in runs.columns if c not in ID_COLUMNS and c not in extra]
    ]
    return Runs(runs=runs, generations=frames[0], populations=frames[1], overrides=keys)


def load_run(run_dir: str | Path) -> Runs:
    """Read one run directory as tidy frames (the same shape as load_runs).

    Args:
        run_dir: the run directory (it holds config.yaml).

    Returns:
        Its runs (one row), generations and populations frames.

    Raises:
        LoadError: not a cone_mj run directory, or not readable (one line naming the path).
    """
    run_dir = Path(run_dir)
    if not (run_dir / CONFIG).is_file():
        raise LoadError(f"{run_dir}: not a cone_mj run directory (no {CONFIG})")
    return load_runs(run_dir)


def splits(frame: pd.DataFrame, key: str) -> bool:
    """Whether a key's values split the runs into data sets compared apart.

    Args:
        frame: the runs' rows (runs.csv's shape).
        key: an identity or override column of frame.

    Returns:
        True where its values differ; for a method parameter, only where one method has two values (CCGA's
        focal beside MESP's participations is each method's own rule, not two settings).
    """
    if not key.startswith(METHOD_PARAMS):
        return frame[key].astype(str).nunique() > 1
    return bool(len(frame) and (frame.groupby("method")[key].nunique() > 1).any())


def everywhere(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """The runs of a method without a splitting parameter copied into each of its values.

    Args:
        runs: the runs' rows.
        keys: method parameter columns that split the data sets.

    Returns:
        runs, where a run holds None in a key (CNE has no credit) once per value the others hold, so it is
        compared with the methods of every data set.
    """
    for k in keys:
        values = list(dict.fromkeys(runs[k].dropna()))
        alone = runs[k].isna()
        if values and alone.any():
            copies = [runs[alone].assign(**{k: v}) for v in values]
            runs = pd.concat([runs[~alone], *copies], ignore_index=True)
    return runs
