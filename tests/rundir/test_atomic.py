"""Every file the runner writes into a run directory is written whole or not at all (files.atomic_write): a
disk that fills up halfway through a write leaves the previous file intact (or none: never a 0-byte
config.yaml) and no temporary file."""

import errno
import json

import numpy as np
import pytest

from cone_mj.rundir import best_team, config_file, files, metrics, provenance


class _FullDisk:
    """open() whose binary writes fail with ENOSPC after writing half of their data, like a disk filling
    up."""

    def __call__(self, path, mode="r", *args, **kwargs):
        import builtins

        f = builtins.open(path, mode, *args, **kwargs)
        if "w" in mode and "b" in mode:

            def write(data, _write=f.write):
                _write(data[: len(data) // 2])
                raise OSError(errno.ENOSPC, "No space left on device", str(path))

            f.write = write
        return f


def _files(folder):
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def test_a_write_that_fails_halfway_keeps_the_previous_file_and_leaves_no_temporary_file(
    tmp_path, monkeypatch
):
    target = tmp_path / files.SUMMARY
    files.atomic_write(target, b'{"old": true}\n')
    monkeypatch.setattr(files, "open", _FullDisk(), raising=False)
    with pytest.raises(OSError, match="No space left"):
        files.atomic_write(target, b'{"new": true}\n' * 1000)
    assert _files(tmp_path) == {files.SUMMARY: b'{"old": true}\n'}


def test_no_file_of_a_new_run_is_left_empty_or_partial_on_a_full_disk(tmp_path, monkeypatch):
    class Method:
        class state:  # noqa: N801
            run_best_team, run_best_fitness, run_best_generation = np.zeros((2, 3)), 1.5, 0

        class params:  # noqa: N801
            hidden_units, neuron_genes = 6, 24

    class Setup:
        method, seed = "cne", 0

        class task:  # noqa: N801
            name = "pursuit"

    monkeypatch.setattr(files, "open", _FullDisk(), raising=False)
    writers = [
        lambda: config_file.write_config(tmp_path, {"seed": 0, "method": {"name": "cne"}}),
        lambda: provenance.write_versions(tmp_path),
        lambda: metrics.MetricsFile.create(tmp_path / files.METRICS, ["generation", "best_fitness"]),
        lambda: best_team.write_best_team(tmp_path, Setup, Method),
    ]
    for write in writers:
        with pytest.raises(OSError, match="No space left"):
            write()
    assert _files(tmp_path) == {}  # no config.yaml of 0 bytes, no temporary file
    monkeypatch.undo()
    for write in writers:
        write()
    assert sorted(_files(tmp_path)) == sorted([files.BEST_TEAM, files.CONFIG, files.METRICS, files.VERSIONS])
    assert json.loads((tmp_path / files.VERSIONS).read_text())["python"]
    with pytest.raises(FileExistsError):  # a run never replaces its config
        config_file.write_config(tmp_path, {"seed": 1})
