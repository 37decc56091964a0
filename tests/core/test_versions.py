"""core/versions.py is the one home of version facts: cone_mj's own version is its installed metadata, and
versions.json keeps its keys; a run recorded before 2026-12-24 with a '-dirty' commit resumes without a
warning at the commit it started from (docs/reproducibility.md)."""

import json
from importlib import metadata

import cone_mj
from cone_mj.core import versions
from cone_mj.rundir import provenance


def test_cone_mjs_version_is_its_installed_metadata():
    assert cone_mj.__version__ == versions.own() == metadata.version("cone_mj")
    assert versions.line().startswith(f"{versions.own()} (mujoco {metadata.version('mujoco')}, numpy ")


def test_versions_json_keeps_its_keys_in_order():
    keys = ["python", "cone_mj", "mujoco", "dm_control", "numpy", "hydra-core", "extra-pkg-xyz"]
    found = versions.recorded(("extra-pkg-xyz",))
    assert list(found) == [*keys, "cone_mj_commit", "cpu", "numpy_simd"] and found["extra-pkg-xyz"] is None


def test_an_older_dirty_commit_is_compared_without_its_mark(tmp_path, monkeypatch):
    now = {**versions.recorded(), "cone_mj_commit": "1" * 40}
    monkeypatch.setattr(versions, "recorded", lambda extra=(): now)  # HEAD may move while the test runs
    path = tmp_path / "versions.json"
    path.write_text(json.dumps({**now, "cone_mj_commit": "1" * 40 + "-dirty"}))
    assert provenance.version_changes(tmp_path) == []
    path.write_text(json.dumps({**now, "cone_mj_commit": "0" * 40 + "-dirty"}))
    assert provenance.version_changes(tmp_path) == [f"cone_mj_commit {'0' * 40} -> {'1' * 40}"]
