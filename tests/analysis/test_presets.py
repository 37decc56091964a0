"""The experiment presets compose, plan, state their size, and a smoke sweep through one runs."""

import math
import re

import pytest
import yaml

from cone_mj.analysis.results import load_runs
from cone_mj.core.paths import conf_dir
from cone_mj.experiment.callbacks import sweep_jobs
from cone_mj.experiment.cli import compose
from cone_mj.experiment.plan import plan
from cone_mj.resolve.config_schema import to_plain
from tests.analysis.conftest import sweep_in

PRESETS = ("fig14", "fig15", "validation", "idle")


def _params(name: str) -> dict:
    return yaml.safe_load((conf_dir() / "experiment" / f"{name}.yaml").read_text())["hydra"]["sweeper"][
        "params"
    ]


def test_every_preset_is_listed_here():
    assert {p.stem for p in (conf_dir() / "experiment").glob("*.yaml")} == set(PRESETS)


@pytest.mark.parametrize("name", PRESETS)
def test_a_preset_states_its_size_and_every_method_and_task_plans(name):
    text = (conf_dir() / "experiment" / f"{name}.yaml").read_text()
    assert text.startswith("# @package _global_")
    jobs = sweep_jobs([f"{k}={v}" for k, v in _params(name).items()])
    stated = int(re.search(r"= (\d+) runs", text).group(1))
    assert len(jobs) == stated
    axes = {k: sorted({j[i].partition("=")[2] for j in jobs}) for i, k in enumerate(_params(name))}
    assert math.prod(len(v) for v in axes.values()) == stated
    base = to_plain(compose([f"+experiment={name}"]))
    task_key = next(k for k in axes if k.startswith("task."))
    probes = [(m, axes[task_key][0]) for m in axes["method"]] + [
        (axes["method"][0], t) for t in axes[task_key]
    ]
    for method, task in probes:  # plan (without running) every method and every task of the preset
        # each job composes its method's group (conf/method: MESP's and CONE's credit), as the sweep does
        composed = to_plain(compose([f"+experiment={name}", f"method={method}"]))
        config = {**composed, "task": {**composed["task"], task_key.split(".")[1]: int(task)}}
        assert plan(config).method == method
    if name == "validation":
        assert base["task"]["name"] == "validation"


@pytest.mark.parametrize("name", PRESETS)
def test_a_preset_plans_at_lab_scale_with_the_run_line_its_header_gives(name):
    """Each preset's `# Run:` line (lab, plus the arena every team type fits in where it sweeps team
    types)."""
    text = (conf_dir() / "experiment" / f"{name}.yaml").read_text()
    line = re.search(r"# Run: cone-mj -m (.+?)   \(", text).group(1).split()
    base = to_plain(compose(line))
    task_key = next(k for k in _params(name) if k.startswith("task."))
    largest = max(
        int(v)
        for v in sweep_jobs([f"{task_key}={_params(name)[task_key]}"])
        for v in [v[0].partition("=")[2]]
    )
    config = {**base, "task": {**base["task"], task_key.split(".")[1]: largest}}
    assert plan(config).config["protocol"]["name"] == "lab"


def test_a_smoke_sweep_through_a_preset_runs(tmp_path):
    sweep = sweep_in(
        tmp_path,
        [
            "+experiment=fig15",
            "method=cone,cone-1",
            "task.team_type=1",
            "seed=0",
            "protocol=smoke",
            "protocol.generations=1",
            "workers=0",
            "protocol.iterations=20",
        ],
    )
    runs = load_runs(sweep)
    assert sorted(runs.runs["method"]) == ["cone", "cone-1"]  # the command line narrows the preset's axes
    assert set(runs.runs["experiment"]) == {"fig15"} and set(runs.runs["team_type"]) == {1}
    assert runs.runs["complete"].all()
