"""`Problem(run_dir=..., algorithm=...)` (issue 39): a run directory as it goes, its best team chosen as the
built-ins choose theirs, and resume: docs/extending.md's evolution strategy killed (three ways) and run again
writes the uninterrupted run's metrics.csv, best team and summary.json."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import numpy as np
import pytest

import cone_mj
from cone_mj.rundir.metrics import WALL_COLUMNS

ROOT = Path(__file__).resolve().parents[2]
FAST = {"workers": 0, "protocol__iterations": 20, "protocol__generations": 2}  # 146 evaluations
WALL_SUMMARY = ("wall_seconds", "segments", "run_dir")


class Killed(BaseException):
    """A kill: nothing after it runs in the segment (the `with` block releases the directory)."""


def es_block() -> str:
    """docs/extending.md's evolution strategy that writes a run directory (the block calling save_state)."""
    text = (ROOT / "docs" / "extending.md").read_text()
    (code,) = [c for c in re.findall(r"^```python\n(.*?)^```", text, re.S | re.M) if "save_state" in c]
    return code


def run_es(where: Path, monkeypatch, kills=()) -> None:
    """Run the docs' block in `where` on smoke's 20-iteration epochs; each kill ('evaluate', g) or
    ('save_state', g) stops a segment at generation g (before that evaluate, or after its row before its
    save), and the block is run again until it finishes."""
    kills = list(kills)

    class Fast(cone_mj.Problem):
        def __init__(self, *args, **kw):
            super().__init__(*args, **{**kw, **FAST})

        def evaluate(self, teams):
            if kills and kills[0] == ("evaluate", self.generation):
                kills.pop(0)
                raise Killed
            return super().evaluate(teams)

        def save_state(self, state):
            if kills and kills[0] == ("save_state", self.generation - 1):
                kills.pop(0)
                raise Killed
            super().save_state(state)

    monkeypatch.chdir(where)
    monkeypatch.setattr(cone_mj, "Problem", Fast)
    for _ in range(len(kills) + 1):
        try:
            exec(compile(es_block(), "docs/extending.md", "exec"), {})
            break
        except Killed:
            if kills and kills[0][0] == "half-line":  # killed while appending a row
                kills.pop(0)
                with open(where / "runs/my-es-seed0/metrics.csv", "a") as f:
                    f.write("3,0.12")
    assert not kills


def rows(run_dir: Path) -> list[dict]:
    with open(run_dir / "metrics.csv", newline="") as f:
        return [{k: v for k, v in r.items() if k not in WALL_COLUMNS} for r in csv.DictReader(f)]


def summary(run_dir: Path) -> dict:
    """summary.json without the wall-clock fields and the source commit (a commit of the checkout while the
    two runs ran moves it; the code is the same)."""
    data = json.loads((run_dir / "summary.json").read_text())
    data["versions"] = {k: v for k, v in data.get("versions", {}).items() if k != "cone_mj_commit"}
    return {k: v for k, v in data.items() if k not in WALL_SUMMARY}


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    where = tmp_path_factory.mktemp("es_whole")
    with pytest.MonkeyPatch.context() as mp:
        run_es(where, mp)
    return where / "runs/my-es-seed0"


def test_killed_three_ways_and_resumed_equals_uninterrupted(uninterrupted, tmp_path, monkeypatch):
    # before generation 2's evaluate; after generation 3's row, before its save (the row is written again);
    # then half a row appended as by a kill mid-write
    run_es(tmp_path, monkeypatch, [("evaluate", 2), ("save_state", 3), ("half-line",)])
    resumed = tmp_path / "runs/my-es-seed0"
    assert len(rows(uninterrupted)) == 6
    assert rows(resumed) == rows(uninterrupted)
    assert summary(resumed) == summary(uninterrupted)
    assert json.loads((resumed / "summary.json").read_text())["segments"] == 3
    with np.load(resumed / "best_team.npz") as a, np.load(uninterrupted / "best_team.npz") as b:
        assert all(np.array_equal(a[k], b[k]) for k in ("team", "fitness", "generation", "method"))


def test_the_run_directory_holds_the_built_ins_files(uninterrupted):
    names = {p.name for p in uninterrupted.iterdir()}
    assert {
        "config.yaml",
        "versions.json",
        "metrics.csv",
        "best_team.npz",
        "summary.json",
        "checkpoint",
    } <= names
    s = json.loads((uninterrupted / "summary.json").read_text())
    assert s["method"] == "my-es" and s["complete"] and s["evaluations"] == 144 == s["generations_done"] * 24
    assert s["outside"] == {
        "kind": "problem",
        "budget": 146,
        "budget_unit": "team evaluations",
        "reference_method": "cone",
        "reference_params": {"credit": "participations"},  # conf/method/cone.yaml names its credit
    }
    assert s["validation_evaluations"] == 6 * 5 and s["best_chosen_by"] == "validation on 5 lifetimes"
    with cone_mj.Problem(protocol="smoke", seed=0, protocol__approach_weight=0.3, **FAST) as p:
        with np.load(uninterrupted / "best_team.npz") as f:
            assert p.score(f["team"]) == s["test"]  # the held-out test of the best team


def test_the_best_team_is_the_best_validated_candidate(tmp_path):
    teams = np.random.default_rng(1).uniform(0, 1, size=(3, 8, 3, 144))
    with cone_mj.Problem(protocol="smoke", run_dir=tmp_path / "r", algorithm="t", **FAST) as p:
        for batch in teams:
            p.evaluate(batch)
        assert p.validation_evaluations == 15 and p.evaluations == 24  # validation is not the budget's
        s = p.finish()
    with cone_mj.Problem(protocol="smoke", **FAST) as plain:
        scores = [plain.validate(b[int(np.argmax(plain.evaluate(b)))]) for b in teams]
    got = [float(r["validation_fitness"]) for r in rows(tmp_path / "r")]
    assert got == scores
    assert [float(r["run_best_fitness"]) for r in rows(tmp_path / "r")] == list(np.maximum.accumulate(scores))
    assert s["best_fitness"] == max(scores) and s["best_generation"] == int(np.argmax(scores))


def test_a_finished_run_and_another_run_are_refused(uninterrupted, tmp_path):
    kw = {"protocol": "smoke", "protocol__approach_weight": 0.3, "algorithm": "my-es", **FAST}
    with pytest.raises(ValueError, match=r"holds a finished run \(summary.json\): give a new run_dir$"):
        cone_mj.Problem(run_dir=uninterrupted, params={"sigma": 0.3, "lr": 0.5, "n": 24}, **kw)
    with cone_mj.Problem(run_dir=tmp_path / "r", seed=0, **kw) as p:
        p.evaluate(np.zeros((2, 3, 144)))
    with pytest.raises(ValueError) as e:
        cone_mj.Problem(run_dir=tmp_path / "r", seed=1, **kw)
    assert (
        str(e.value) == f"run directory {tmp_path / 'r'} holds another run: its config.yaml differs at seed"
    )
    with cone_mj.Problem(
        run_dir=tmp_path / "r", seed=0, **{**kw, "workers": 1}
    ) as p:  # where it runs may change
        assert (p.evaluations, p.generation) == (2, 1)


@pytest.mark.parametrize(
    "kw,line",
    [
        (
            {"algorithm": "My ES"},
            "algorithm='My ES' is not allowed: give a lower-case name of letters, digits",
        ),
        ({"algorithm": "cne"}, "algorithm='cne' is not allowed: it names a built-in method (cne, ccga"),
        ({"algorithm": "e", "params": {"f": object()}}, "params={'f': <object object at"),
        ({"algorithm": "e", "params": [1]}, "params=[1] is not allowed: give a dict of JSON values (a list"),
        ({}, "run_dir= needs algorithm=: the name the run is reported under (lower case, e.g. 'my-es')"),
    ],
)
def test_bad_names_and_params_are_one_line_and_write_nothing(tmp_path, kw, line):
    with pytest.raises(ValueError) as e:
        cone_mj.Problem(protocol="smoke", run_dir=tmp_path / "r", **kw)
    assert str(e.value).startswith(line) and "\n" not in str(e.value)
    assert not (tmp_path / "r").exists()


def test_without_a_run_directory_the_run_calls_are_one_line():
    p = cone_mj.Problem(protocol="smoke", **FAST)
    for call in (p.finish, p.load_state, lambda: p.save_state({})):
        with pytest.raises(
            ValueError, match=r"^\w+\(\) is not allowed without run_dir=: there is no run directory$"
        ):
            call()
    with pytest.raises(ValueError, match=r"^algorithm='x' and params= are not allowed without run_dir="):
        cone_mj.Problem(protocol="smoke", algorithm="x")


@pytest.mark.parametrize(
    "state,line",
    [
        ({"a": np.array(["x"])}, "state['a'] of dtype <U1 is not allowed: arrays hold numbers or booleans"),
        ({"f": object()}, "state['f'] of type object is not allowed: give numpy arrays or JSON values"),
        ({1: 2}, "state key 1 is not allowed: give non-empty strings without '/'"),
        ([1], "state of type list is not allowed: give a dict"),
    ],
)
def test_a_bad_state_is_one_line_and_nothing_is_saved(tmp_path, state, line):
    with cone_mj.Problem(protocol="smoke", run_dir=tmp_path / "r", algorithm="t", **FAST) as p:
        with pytest.raises(ValueError) as e:
            p.save_state(state)
        assert str(e.value).startswith(line)
        with pytest.raises(ValueError, match=r"^finish\(\) is not allowed before an evaluate\(\)"):
            p.finish()
    assert not (tmp_path / "r").exists()


def test_the_state_comes_back_without_pickle(tmp_path):
    state = {"m": np.arange(6.0).reshape(2, 3), "k": np.int64(3), "rng": {"s": 2**70}, "t": (1, "a")}
    with cone_mj.Problem(protocol="smoke", run_dir=tmp_path / "r", algorithm="t", **FAST) as p:
        p.save_state(state)
    with cone_mj.Problem(protocol="smoke", run_dir=tmp_path / "r", algorithm="t", **FAST) as p:
        back = p.load_state()
    assert np.array_equal(back["m"], state["m"]) and back["k"] == 3 and type(back["k"]) is int
    assert back["rng"] == {"s": 2**70} and back["t"] == [1, "a"]


def test_with_validation_off_the_batchs_own_fitness_chooses(tmp_path):
    off = {**FAST, "+method.params.validation_lifetimes": 0}
    teams = np.random.default_rng(2).uniform(0, 1, size=(2, 6, 3, 144))
    with cone_mj.Problem(protocol="smoke", run_dir=tmp_path / "r", algorithm="t", **off) as p:
        best = [float(np.max(p.evaluate(b))) for b in teams]
        s = p.finish()
    assert p.validation_evaluations == 0 and s["best_chosen_by"] == "the generation's own score"
    assert s["best_fitness"] == max(best) and [r["validation_fitness"] for r in rows(tmp_path / "r")] == [
        "",
        "",
    ]
