"""A disk that is full before the first generation (issue 20): 20 KB free left a 0-byte config.yaml whose
printed resume= then failed, 8 KB a Hydra traceback and a truncated .hydra/hydra.yaml. Now: one line, exit 1,
and no run directory, since nothing of the run could be kept."""

import errno

from .helpers import cli


def _full(*args, **kwargs):
    # as a write on a full disk raises, with no filename
    raise OSError(errno.ENOSPC, "No space left on device")


def test_a_full_disk_at_config_yaml_keeps_nothing_and_says_so(tmp_path, monkeypatch, capsys):
    import cone_mj.rundir.config_file as config

    monkeypatch.setattr(config, "atomic_write", _full)
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(
        capsys, "protocol=smoke", "workers=0", "render=false", f"hydra.run.dir={tmp_path / 'run'}"
    )
    assert code == 1 and err.count("\n") == 1, err
    assert "No space left on device; nothing of the run was kept: fix that and start it again" in err, err
    assert "resume=" not in err and not (tmp_path / "run").exists()


def test_a_full_disk_at_hydras_own_files_keeps_nothing_and_says_so(tmp_path, monkeypatch, capsys):
    import hydra.core.utils as hydra_utils

    def half_then_full(cfg, filename, output_dir):
        output_dir.mkdir(parents=True, exist_ok=True)
        (output_dir / filename).write_text("hydra:\n  run:\n")  # what got written before the disk filled
        _full()

    monkeypatch.setattr(hydra_utils, "_save_config", half_then_full)
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(
        capsys, "protocol=smoke", "workers=0", "render=false", f"hydra.run.dir={tmp_path / 'run'}"
    )
    assert code == 1 and err.count("\n") == 1 and "Traceback" not in err, err
    # Hydra's error names no file and no public API says which it was writing: the line names its directory
    assert "/run/.hydra: No space left on device; nothing of the run was kept" in err, err
    assert not (tmp_path / "run").exists()
