"""A job is planned once, by the callback before Hydra writes its directory, and runs that Plan; a refused job
is one line, exit code 2 and no run directory with the basic and the joblib launcher (optuna's:
test_hydra_plugins.py); a task family with its own selector runs."""

import pytest
from hydra.core.config_store import ConfigStore

from cone_mj.experiment import job
from cone_mj.rundir import read_config
from cone_mj.tasks import registry
from cone_mj.tasks.registry import TaskFamily, pursuit

from .helpers import SMOKE, cli, run_dirs

ONE_GENERATION = [*SMOKE, "protocol.generations=1"]


@pytest.fixture
def plans(monkeypatch):
    """Count the plans made (callback and job plan through job.plan)."""
    made = []
    real = job.plan

    def counting(cfg):
        made.append(1)
        return real(cfg)

    monkeypatch.setattr(job, "plan", counting)
    return made


def test_a_run_is_planned_once(tmp_path, monkeypatch, capsys, plans):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, *ONE_GENERATION)
    assert code == 0, err
    assert len(plans) == 1 and len(run_dirs(tmp_path)) == 1


def test_each_job_of_a_sweep_is_planned_once_before_the_first_runs(tmp_path, monkeypatch, capsys, plans):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "-m", *ONE_GENERATION, "seed=0,1")
    assert code == 0, err
    assert len(plans) == 2
    jobs = sorted((tmp_path / "runs" / "multirun").glob("*/*/summary.json"))
    assert [read_config(p.parent)["seed"] for p in jobs] == [0, 1]


def test_a_joblib_sweep_runs_the_plans_made_before_it(tmp_path, monkeypatch, capsys):
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(
        capsys, "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", *ONE_GENERATION, "seed=0,1"
    )
    assert code == 0, err
    assert len(list((tmp_path / "runs" / "multirun").glob("*/*/summary.json"))) == 2


@pytest.mark.parametrize("launcher", [[], ["hydra/launcher=joblib"]], ids=["basic", "joblib"])
def test_a_refused_sweep_job_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, capsys, launcher):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "-m", *launcher, *ONE_GENERATION, "seed=0,1", "+method.params.bst=0,7")
    assert code == 2
    assert err.startswith(
        "cone-mj: error: method cone: method.params.bst=7 is not allowed: it must be a number in"
    )
    assert err.count("\n") == 1, err
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").rglob("*"))


def test_a_task_family_sharing_a_builtin_selector_runs_with_its_default(tmp_path, monkeypatch, capsys):
    """A family added after the schema was built that selects by team_type (a key the schema has) reaches the
    planner and runs with its default; its task/<name> default is the one the schema stores in Hydra's
    ConfigStore. (A family with a selector of its own comes by entry point, before the schema:
    tests/tasks/test_outside_task.py.)"""
    toy = TaskFamily("toy", "team_type", (1, 2), 1, lambda team_type, **o: pursuit(2, **o))
    monkeypatch.setattr(registry, "TASKS", {**registry.TASKS, "toy": toy})
    monkeypatch.setitem(
        ConfigStore.instance().repo, "task", dict(ConfigStore.instance().repo.get("task", {}))
    )
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "task=toy", *ONE_GENERATION)
    assert code == 0, err
    [run] = run_dirs(tmp_path)
    assert run.name.endswith("_cone_toy1_smoke_seed0") and (run / "summary.json").is_file()
    assert read_config(run)["task"]["name"] == "toy"
