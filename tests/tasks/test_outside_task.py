"""A task family from outside cone_mj: docs/extending.md's example package, written into tmp_path with a
dist-info that declares its `cone_mj.tasks` entry point, is a task like the built-ins with 0 edits in cone_mj:
the registry lists it, get_task, EvaluatorFactory and cone_mj.load build it, and it runs from the command line
with its own selector. Broken entry points are one line each."""

from __future__ import annotations

import logging
import os
import re
import subprocess
import sys
from pathlib import Path

from cone_mj.tasks import registry
from tests import distributions

ROOT = Path(__file__).resolve().parents[2]


def write_distribution(root: Path, dist: str, entry_points: dict[str, str], files: dict[str, str]) -> None:
    """An installed distribution as pip leaves it: its files and <dist>.dist-info with the task entry
    points."""
    distributions.write_distribution(root, dist, registry.ENTRY_POINTS, entry_points, files)


def doc_package() -> dict[str, str]:
    """docs/extending.md's task example: path -> text."""
    text = (ROOT / "docs" / "extending.md").read_text()
    files = dict(re.findall(r"```\w*\n# file: (\S+)\n(.*?)```", text, flags=re.S))
    return {p: b for p, b in files.items() if p.startswith("cone_ot/")}


BUILD = """
import numpy as np
import cone_mj
from cone_mj.evaluate.factory import EvaluatorFactory
from cone_mj.resolve.task import task_tag
from cone_mj.tasks import TASK_NAMES, ALL_TASKS, get_task
from cone_mj.tasks.registry import SELECTORS, TASKS

print("names", *TASK_NAMES)
print("selectors", *SELECTORS)
print("tasks", sum(name == "open-field" for name, _ in ALL_TASKS))
print("default", get_task("open-field").name, get_task("open-field").world.arena_side)
print("tag", TASKS["open-field"].tag(4))
ev = EvaluatorFactory.make("open-field", predators=2, n_epochs=1, iterations=10, prey="braitenberg")()
team = np.zeros((1, 2, 144))
print("fitness", ev.evaluate(team, np.array([0], np.uint64)).team_fitness.shape)
env = cone_mj.load("open-field", predators=4, seed=0, iterations=5, prey="braitenberg")
step = env.reset()
print("load", env.task.spec.name, len(step.observation["ir"]))
try:
    get_task("open-field", team_type=2)
except ValueError as e:
    print("wrong selector:", e)
"""


def test_a_task_family_from_outside_is_listed_and_built(tmp_path):
    site = tmp_path / "site"
    write_distribution(site, "cone-ot", {"open-field": "cone_ot"}, doc_package())
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), str(ROOT)])}
    done = subprocess.run(
        [sys.executable, "-c", BUILD], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    out = dict(line.split(" ", 1) for line in done.stdout.splitlines())
    assert (
        out["names"] == "pursuit validation open-field" and out["selectors"] == "team_type task_id predators"
    )
    assert out["tasks"] == "3" and out["default"] == "open-field/predators_3 2.0" and out["tag"] == "field4"
    assert out["fitness"] == "(1,)" and out["load"] == "open-field/predators_4 4"
    assert out["wrong"] == "selector: team_type=2 is not allowed for task 'open-field': use predators"
    assert "warn" not in done.stderr.lower(), done.stderr


def test_a_broken_task_entry_point_is_one_line_and_the_others_still_register(tmp_path, monkeypatch, caplog):
    site = tmp_path / "site"
    files = {
        "broken_task_a.py": "import no_such_module_anywhere\n",
        "broken_task_b.py": "VALUE = 1\n",
        "broken_task_c.py": "from cone_mj.tasks.registry import TASKS\n\nTAKEN = TASKS['pursuit'].__class__("
        "'pursuit', 'team_type', (1,), 1, None)\n",
    }
    # names of their own: modules stay in sys.modules, and the methods' test has its broken_*
    eps = {
        "a": "broken_task_a",
        "b": "broken_task_b:VALUE",
        "c": "broken_task_c",
    }
    write_distribution(site, "broken-dist", eps, files)
    before = registry.TASK_NAMES
    monkeypatch.syspath_prepend(str(site))
    registry.tasks.cache_clear()
    try:
        with caplog.at_level(logging.WARNING, logger=registry.__name__):
            names = registry.TASK_NAMES
    finally:
        registry.tasks.cache_clear()
    assert names == before == ("pursuit", "validation")
    lines = {
        r.getMessage().split(" = ")[0].removeprefix("entry point "): r.getMessage() for r in caplog.records
    }
    assert sorted(lines) == ["a", "b", "c"], lines
    assert all(
        "\n" not in line and "of broken-dist 0.1 (cone_mj.tasks) is skipped" in line
        for line in lines.values()
    )
    assert "ModuleNotFoundError: No module named" in lines["a"] and "names neither a TaskFamily" in lines["b"]
    assert "task name 'pursuit' is taken" in lines["c"]


def test_a_task_family_from_outside_runs_from_the_command_line_with_its_own_selector(tmp_path):
    site, work = tmp_path / "site", tmp_path / "work"
    write_distribution(site, "cone-ot", {"open-field": "cone_ot"}, doc_package())
    work.mkdir()
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), str(ROOT)])}
    env.pop("HYDRA_FULL_ERROR", None)

    def cone_mj(*args):
        return subprocess.run(
            [sys.executable, "-m", "cone_mj", "task=open-field", *args],
            cwd=work,
            env=env,
            capture_output=True,
            text=True,
            timeout=900,
        )

    helped = cone_mj("--help")
    assert helped.returncode == 0 and re.search(
        r"task\.predators=N +task=open-field: predators 2-4 +\(default 3\)", helped.stdout
    ), helped.stdout
    wrong = cone_mj("task.team_type=2", "protocol=smoke")
    assert wrong.returncode == 2 and wrong.stderr.strip().splitlines() == [
        "cone-mj: error: task.team_type=2 is not allowed for task=open-field: use task.predators"
    ]
    bad = cone_mj("task.predators=5", "protocol=smoke")
    assert (
        bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "task.predators=5" in bad.stderr
    )
    assert not (work / "runs").exists()
    done = cone_mj(
        "task.predators=2", "protocol=smoke", "protocol.generations=1", "workers=0", "render=false"
    )
    assert done.returncode == 0, done.stderr
    [run_dir] = (work / "runs").iterdir()
    assert run_dir.name.endswith("_cone_field2_smoke_seed0") and (run_dir / "metrics.csv").is_file()
    assert "predators: 2" in (run_dir / "config.yaml").read_text() and "open-field/predators_2" in done.stdout
