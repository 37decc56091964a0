"""A method from outside cone_mj: docs/extending.md's example package, written into tmp_path with a dist-info
that declares its `cone_mj.methods` entry point, is a method like the built-ins with 0 edits in cone_mj or its
tests: the registry suite passes for it, `cone-mj method=random-search` runs, --help and the errors list it.
Broken entry points are one line each."""

from __future__ import annotations

import logging
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from cone_mj.evo import registry
from tests import distributions

ROOT = Path(__file__).resolve().parents[2]
NAME = "random-search"
REGISTRY_SUITE = ["tests/experiment/test_registries.py", "tests/evo/test_budget.py"]


def doc_files() -> dict[str, str]:
    """path -> text of every code block of docs/extending.md that starts with `# file: PATH`."""
    text = (ROOT / "docs" / "extending.md").read_text()
    blocks = re.findall(r"```\w*\n# file: (\S+)\n(.*?)```", text, flags=re.S)
    return {path: body for path, body in blocks}


def write_distribution(root: Path, dist: str, entry_points: dict[str, str], files: dict[str, str]) -> None:
    """An installed distribution as pip leaves it: its files and <dist>.dist-info with the entry points."""
    distributions.write_distribution(root, dist, registry.ENTRY_POINTS, entry_points, files)


def run(args, root: Path, cwd: Path, timeout=900) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(root), str(ROOT)]), "PYTHONUNBUFFERED": "1"}
    env.pop("HYDRA_FULL_ERROR", None)
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )


@pytest.fixture
def outside(tmp_path) -> Path:
    """docs/extending.md's package (the module only, no YAML), installed under tmp_path/site."""
    files = {p: b for p, b in doc_files().items() if p.startswith("cone_rs/") and p.endswith(".py")}
    assert list(files) == ["cone_rs/__init__.py"]
    write_distribution(tmp_path / "site", "cone-rs", {NAME: "cone_rs"}, files)
    return tmp_path / "site"


def test_the_registry_suite_passes_for_a_method_from_outside(outside):
    done = run(["-m", "pytest", "-q", "-rA", "-p", "no:cacheprovider", *REGISTRY_SUITE], outside, ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    ran = {
        line.split("::")[1].partition("[")[0]
        for line in done.stdout.splitlines()
        if line.startswith("PASSED") and re.search(rf"[\[=-]{NAME}[\]-]", line)
    }
    per_method = {
        "test_every_registered_name_composes",
        "test_a_method_name_is_written_once",
        "test_a_name_fixes_its_flags",
        "test_each_params_class_owns_its_population_size_and_spends_the_budget",
        "test_params_round_trip_through_json",
        "test_a_method_runs_generations_in_one_batch_per_phase",
        "test_a_method_is_deterministic_and_resumes_exactly",
        "test_a_method_is_planned_from_the_command_line",
    }
    assert ran == per_method, done.stdout[-3000:]  # every per-method property was asked of the new method too
    assert " passed" in done.stdout and "skipped" not in done.stdout


def test_the_command_line_runs_lists_and_names_a_method_from_outside(outside, tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    done = run(
        [
            "-m",
            "cone_mj",
            f"method={NAME}",
            "protocol=smoke",
            "protocol.generations=1",
            "workers=0",
            "render=false",
        ],
        outside,
        work,
    )
    assert done.returncode == 0, done.stderr
    [run_dir] = (work / "runs").iterdir()
    assert (
        NAME in run_dir.name and (run_dir / "metrics.csv").is_file() and (run_dir / "best_team.npz").is_file()
    )
    assert f"name: {NAME}" in (run_dir / "config.yaml").read_text()
    assert "warn" not in done.stderr.lower(), done.stderr
    shown = run(["-m", "cone_mj", "--help"], outside, work)
    assert shown.returncode == 0 and f"| {NAME}  (default cone)" in shown.stdout
    bad = run(["-m", "cone_mj", "method=nope"], outside, work)
    assert bad.returncode == 2
    assert bad.stderr.strip().splitlines() == [
        f"cone-mj: error: method=nope is not allowed: choose one of {', '.join(registry.method_names())}, "
        f"{NAME}"
    ]


def test_a_yaml_on_a_plugins_search_path_is_the_methods_config(tmp_path):
    """docs/extending.md's optional YAML, found through its SearchPathPlugin: Hydra reads it alone (no
    warning)."""
    # the task example is not this one
    files = {p: b for p, b in doc_files().items() if not p.startswith("cone_ot/")}
    write_distribution(tmp_path / "site", "cone-rs", {NAME: "cone_rs"}, files)
    done = run(["-m", "cone_mj", f"method={NAME}", "--cfg", "job"], tmp_path / "site", tmp_path)
    assert done.returncode == 0, done.stderr
    assert "spread: 0.5" in done.stdout and done.stderr == "", done.stderr


def test_a_broken_entry_point_is_one_line_and_the_others_still_register(tmp_path, monkeypatch, caplog):
    site = tmp_path / "site"
    files = {
        "broken_a.py": "import no_such_module_anywhere\n",
        "broken_b.py": "VALUE = 1\n",
        "broken_c.py": "from cone_mj.evo.cne import CNE\n\n\nclass Other(CNE):\n    name = 'cne'\n",
        "broken_d.py": "from cone_mj.evo.cne import CNE\n\n\nclass Loud(CNE):\n    name = 'Loud'\n",
    }
    eps = {"a": "broken_a", "b": "broken_b:VALUE", "c": "broken_c", "d": "broken_d:Loud"}
    write_distribution(site, "broken-dist", eps, files)
    before = registry.method_names()
    monkeypatch.syspath_prepend(str(site))
    registry.methods.cache_clear()
    try:
        with caplog.at_level(logging.WARNING, logger=registry.__name__):
            names = registry.method_names()
    finally:
        registry.methods.cache_clear()
    assert names == before  # nothing of the broken distribution, the others as they were
    lines = {
        r.getMessage().split(" = ")[0].removeprefix("entry point "): r.getMessage() for r in caplog.records
    }
    assert sorted(lines) == ["a", "b", "c", "d"], lines
    assert all(
        "\n" not in line and "of broken-dist 0.1 (cone_mj.methods) is skipped" in line
        for line in lines.values()
    )
    assert (
        lines["a"].startswith("entry point a = broken_a ")
        and "ModuleNotFoundError: No module named" in lines["a"]
    )
    assert (
        "entry point b = broken_b:VALUE" in lines["b"]
        and "names no Method or Strategy subclass" in lines["b"]
    )
    assert "entry point c = broken_c" in lines["c"] and "'cne' is taken by cone_mj.evo.cne.CNE" in lines["c"]
    assert "entry point d = broken_d:Loud" in lines["d"] and "'Loud' is not lower case" in lines["d"]
