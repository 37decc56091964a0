"""The loader on a smoke sweep of every method: shapes, keys, values as in the files, incomplete runs."""

import json
import shutil

import numpy as np
import pandas as pd
import pytest

from cone_mj.analysis.results import ID_COLUMNS, LoadError, load_run, load_runs
from cone_mj.analysis.teams import best_team
from cone_mj.rundir.metrics import read
from tests.analysis.conftest import METHODS


@pytest.fixture(scope="module")
def runs(sweep):
    return load_runs(sweep)


def test_one_row_per_run_generation_and_population(runs):
    assert len(runs.runs) == len(METHODS)
    assert sorted(runs.runs["method"]) == sorted(METHODS)
    assert len(runs.generations) == 2 * len(METHODS)
    n_pops = {"cne": 1, "ccga": 3, "mesp": 3, "cone": 3}  # team type 2: three predators
    assert len(runs.populations) == 2 * sum(n_pops.values())
    counts = runs.populations.groupby("method")["population"].nunique().to_dict()
    assert counts == n_pops
    for frame in (runs.runs, runs.generations, runs.populations):
        assert list(frame.columns[: len(ID_COLUMNS)]) == list(ID_COLUMNS)
        assert {"workers", "protocol.generations", "protocol.iterations"} <= set(frame.columns)
    assert runs.swept == ["method"]
    assert set(runs.runs["physics"]) == {"wheels"} and set(runs.runs["task_tag"]) == {"team2"}
    assert runs.runs["complete"].all() and runs.incomplete.empty


def test_every_value_in_the_files_is_in_the_frames(runs):
    for _, run in runs.runs.iterrows():
        rows = read(f"{run['path']}/metrics.csv")
        gens = runs.generations[runs.generations["path"] == run["path"]].reset_index(drop=True)
        pops = runs.populations[runs.populations["path"] == run["path"]]
        for g, row in enumerate(rows):
            for col, text in row.items():
                if text == "":
                    continue
                if col.startswith("pop") and "_" in col:
                    i, name = col[3:].split("_", 1)
                    got = pops[(pops["generation"] == g) & (pops["population"] == int(i))][name].item()
                else:
                    got = gens.loc[g, col]
                assert not pd.isna(got), (col, run["method"])
                assert str(got).lower() == text.lower() or float(got) == float(text), (col, got, text)
        summary = json.loads(open(f"{run['path']}/summary.json").read())
        assert run["test_capture_fitness"] == summary["test"]["capture_fitness"]
        assert run["best_fitness"] == summary["best_fitness"] and run["seed"] == summary["seed"]


def test_load_run_and_a_run_without_summary_is_flagged(sweep, tmp_path):
    one = sorted(p for p in sweep.iterdir() if p.is_dir())[0]
    copy = tmp_path / "multirun" / "x" / one.name
    shutil.copytree(one, copy)
    assert len(load_run(copy).runs) == 1
    (copy / "summary.json").unlink()
    with open(copy / "metrics.csv", "a") as f:  # killed while writing a row
        f.write("2,0.5,0.1")
    got = load_run(copy)
    assert not got.runs["complete"].item() and len(got.incomplete) == 1
    assert got.runs["generations_done"].item() == 2 and got.runs["best_fitness"].notna().all()
    assert "test_capture_fitness" not in got.runs  # no held-out test without summary.json


def test_best_team_rebuilds_the_plan_and_evaluates(sweep):
    run = next(p for p in sorted(sweep.iterdir()) if p.name.endswith("cone_team2_seed0"))
    team = best_team(run)
    assert team.team.shape == (3, 144) and team.setup.method == "cone"
    result = team.evaluate([5, 6])
    assert np.asarray(result.capture_fitness).shape == (2,)


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda d: (d / "metrics.csv").write_text("generation,best_fitness\n0,1\n"), "lacks mean_fitness"),
        (
            lambda d: (d / "metrics.csv").write_text(
                'generation,best_fitness,mean_fitness,max_capture_fitness,mean_capture_fitness\n0,x,"1\n'
            ),
            "damaged",
        ),
        (lambda d: (d / "config.yaml").write_text("method: [\n"), "config.yaml is damaged"),
        (
            lambda d: (d / "config.yaml").write_text("algorithm: cone\n"),
            "not a config of this cone_mj version",
        ),
    ],
)
def test_a_damaged_or_foreign_run_is_one_line_naming_the_file(sweep, tmp_path, damage, message):
    one = sorted(p for p in sweep.iterdir() if p.is_dir())[0]
    shutil.copytree(one, tmp_path / one.name)
    damage(tmp_path / one.name)
    with pytest.raises(LoadError, match=message) as e:
        load_runs(tmp_path)
    assert str(tmp_path / one.name) in str(e.value) and "\n" not in str(e.value)


def test_runs_linked_into_a_folder_are_found_once(sweep, tmp_path):
    """A comparison assembled from several sweeps by symlinks loads like one sweep; a link loop ends."""
    runs = sorted(p for p in sweep.iterdir() if p.is_dir() and (p / "config.yaml").is_file())
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "first").symlink_to(runs[0], target_is_directory=True)
    (tmp_path / "second").symlink_to(runs[1], target_is_directory=True)
    (tmp_path / "a" / "loop").symlink_to(tmp_path, target_is_directory=True)
    got = load_runs(tmp_path)
    assert sorted(got.runs["run"]) == ["first", "second"]  # named as linked


def test_no_runs_is_one_line(tmp_path):
    with pytest.raises(LoadError, match="no cone_mj run directories"):
        load_runs(tmp_path)
    with pytest.raises(LoadError, match="no such directory"):
        load_runs(tmp_path / "nope")


def test_each_run_reads_the_credit_it_used_and_a_method_without_one_is_in_every_data_set(sweep, tmp_path):
    """conf/method gives MESP and CONE credit=participations; a run whose config names no credit (written
    before) used focal, and a focal copy beside the sweep splits MESP's data sets; CNE (no credit) and CCGA
    (one value) are not split, and CNE is compared in each."""
    import yaml

    from cone_mj.analysis.sections import context_keys, tests_of

    camp = tmp_path / "camp"
    shutil.copytree(sweep, camp / "now")
    (mesp,) = (camp / "now").glob("*_mesp_*")
    old = shutil.copytree(mesp, camp / "before" / mesp.name)
    config = yaml.safe_load((old / "config.yaml").read_text())
    config["method"]["params"] = {}
    (old / "config.yaml").write_text(yaml.safe_dump(config))
    runs = load_runs(camp)
    credit = runs.runs.groupby("method")["method.params.credit"].apply(lambda v: sorted(v.dropna()))
    assert credit.to_dict() == {
        "ccga": ["focal"],
        "cne": [],
        "cone": ["participations"],
        "mesp": ["focal", "participations"],
    }
    assert "method.params.credit" in context_keys(runs) and "method.params.credit" in runs.swept
    pairs = tests_of(runs.runs, ["cne", "mesp"], ["method.params.credit"], "test_fitness")[1]
    assert sorted(pairs["method.params.credit"]) == ["focal", "participations"]  # cne vs mesp in each
    assert not context_keys(load_runs(camp / "now"))  # each method's own credit is no second setting
