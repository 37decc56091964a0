"""cone-mj-report on a smoke sweep: report.md's tables match the runs; incomplete runs; idle section; bad
input."""

import json
import shutil

import pandas as pd
import pytest
import yaml

from cone_mj.analysis import bar_figures
from cone_mj.analysis.report import main
from tests.analysis.conftest import METHODS


def _table(text: str, heading: str) -> pd.DataFrame:
    """The first markdown table after `heading`, as strings."""
    lines = text[text.index(heading) :].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("| "))
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip().strip("|").split(" | ")])
    return pd.DataFrame(rows[2:], columns=rows[0])


@pytest.fixture(scope="module")
def made(sweep, tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "rep"
    assert main([str(sweep), "--out", str(out)]) == 0
    return out


def test_the_report_tables_match_the_runs(made, sweep):
    text = (made / "report.md").read_text()
    runs = _table(text, "## Runs")
    assert sorted(runs["method"]) == sorted([*METHODS, "heuristic", "random"])
    base, runs = (
        runs[runs["method"].isin(["heuristic", "random"])],
        runs[~runs["method"].isin(["heuristic", "random"])],
    )
    assert list(base["run"]) == ["heuristic_team2_seed0", "random_team2_seed0"]
    for row in runs.itertuples():
        summary = json.loads((sweep / row.run / "summary.json").read_text())
        assert row.method == summary["method"] and int(row.seed) == summary["seed"]
        assert float(row.best_fitness) == pytest.approx(summary["best_fitness"], rel=1e-3)
        assert float(row.test_capture_fitness) == pytest.approx(summary["test"]["capture_fitness"], rel=1e-3)
    described = _table(text, "### fig14")
    assert list(described["method"]) == [*METHODS, "heuristic", "random"] and set(described["n"]) == {"1"}
    csv = pd.read_csv(made / "runs.csv")
    assert len(csv) == len(METHODS) and len(pd.read_csv(made / "generations.csv")) == 2 * len(METHODS)
    assert len(pd.read_csv(made / "populations.csv")) == 2 * (1 + 3 * 3)
    for png in ("curves_team2.png", "composition_team2.png", "fig14.png"):
        assert (made / "figures" / png).read_bytes()[:4] == b"\x89PNG" and f"figures/{png}" in text
    assert not any(p.name.startswith(".rep") for p in made.parent.iterdir())  # no temporary left


def test_the_regulation_table_sums_the_cone_runs_metrics(made, sweep):
    from cone_mj.rundir.metrics import read

    text = (made / "report.md").read_text()
    reg = _table(text, "## CONE's regulation")
    assert list(reg["method"]) == ["cone"]  # only the CONE family has a regulation
    (cone,) = [p for p in sweep.iterdir() if p.name.endswith("_cone_team2_seed0")]
    rows = read(cone / "metrics.csv")
    assert int(reg["recombinations"][0]) == sum(int(r["n_between_recombinations"]) for r in rows)
    assert int(reg["generations_with_pairs"][0]) == sum(int(r["n_candidate_pairs"]) > 0 for r in rows)
    assert float(reg["gst_first"][0]) == pytest.approx(float(rows[0]["gst"]), rel=1e-3)
    assert float(reg["floor_last"][0]) == pytest.approx(float(rows[-1]["gdm_floor"]), rel=1e-3)
    above = sum(float(r["gst"]) > float(r["gdm_floor"]) for r in rows)
    assert int(reg["generations_gst_above_floor"][0]) == above
    assert (made / "regulation.csv").is_file()


def test_incomplete_runs_are_listed_and_left_out_and_idle_is_compared(sweep, tmp_path):
    src = tmp_path / "runs" / "multirun" / "s"
    shutil.copytree(sweep, src)
    for run in [p for p in src.iterdir() if p.is_dir()]:  # the same runs with idle exclusion on
        twin = run.with_name(run.name + "-idle")
        shutil.copytree(run, twin)
        config = yaml.safe_load((twin / "config.yaml").read_text())
        (twin / "config.yaml").write_text(yaml.safe_dump({**config, "idle_exclusion": True}))
    cone = next(p for p in src.iterdir() if p.name.endswith("_cone_team2_seed0"))
    (cone / "summary.json").unlink()
    assert main([str(src), "--out", str(tmp_path / "rep")]) == 0
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "**Incomplete runs**" in text and str(cone) in text
    described = _table(text, "### fig14")
    n = dict(zip(described["method"] + described["idle_exclusion"], described["n"], strict=True))
    assert "coneno" not in n and n["coneyes"] == "1"  # the incomplete cone run is left out
    idle = _table(text, "## Idle exclusion")
    assert set(idle["method"]) == set(METHODS) - {"cone"}  # cone has no complete run without idle exclusion
    assert set(idle["a"]) == {"no"} and set(idle["b"]) == {"yes"}


def test_a_second_report_replaces_the_first_and_a_failure_keeps_it(made, sweep, monkeypatch):
    before = (made / "report.md").read_text()

    def broken(*args, **kwargs):
        raise RuntimeError("figure failed")

    monkeypatch.setattr(bar_figures, "bars", broken)
    with pytest.raises(RuntimeError):
        main([str(sweep), "--out", str(made)])
    assert (made / "report.md").read_text() == before
    assert not any(p.name.startswith(".rep") for p in made.parent.iterdir())


def _one_line_exit_2(capsys, argv, *needles):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("cone-mj-report: error: ") and "\n" not in err
    for needle in needles:
        assert needle in err
    return err


def test_bad_input_is_one_line_exit_2_and_writes_nothing(sweep, tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    _one_line_exit_2(capsys, [str(empty)], str(empty), "no cone_mj run directories")
    assert list(empty.iterdir()) == []
    foreign = tmp_path / "foreign" / "run"
    shutil.copytree(next(p for p in sweep.iterdir() if p.is_dir()), foreign)
    (foreign / "config.yaml").write_text("algorithm: cone\n")
    _one_line_exit_2(capsys, [str(foreign.parent)], str(foreign / "config.yaml"), "version")
    damaged = tmp_path / "damaged" / "run"
    shutil.copytree(next(p for p in sweep.iterdir() if p.is_dir()), damaged)
    (damaged / "metrics.csv").write_text("generation,best_fitness,mean_fitness\n0,1,\n")
    _one_line_exit_2(capsys, [str(damaged.parent)], str(damaged / "metrics.csv"))
    assert not (damaged.parent / "report").exists()
    afile = tmp_path / "a-file"
    afile.write_text("")
    _one_line_exit_2(capsys, [str(sweep), "--out", str(afile / "rep")], str(afile), "not a directory")
    _one_line_exit_2(capsys, [str(sweep), "--out", str(tmp_path / "no" / "such" / "rep")], "does not exist")
    _one_line_exit_2(capsys, [str(sweep), "--out", "/proc/cone-report"], "/proc", "cannot write")
    _one_line_exit_2(capsys, [str(sweep), "--out", str(afile)], str(afile), "not a directory")
    assert not (tmp_path / "no").exists()


def test_python_dash_m_cone_mj_report_is_the_same_command(tmp_path):
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "cone_mj.report", str(tmp_path)], capture_output=True, text=True
    )
    assert done.returncode == 2 and done.stderr.startswith(f"cone-mj-report: error: {tmp_path}")


def test_the_report_has_the_role_and_lesion_tables_of_every_method(made):
    """Each method's fittest team replayed: role fractions per predator sum to 1 (or 0 without capture
    iterations), and Table 4 has a row per method."""
    from cone_mj.analysis.roles import ROLES

    text = (made / "report.md").read_text()
    roles = _table(text, "## Roles of the fittest teams")
    lesion = _table(text, "## Behavioural lesion")
    assert sorted(roles["method"]) == sorted(METHODS) and sorted(lesion["method"]) == sorted(METHODS)
    per_predator = pd.read_csv(made / "roles.csv")
    sums = per_predator[[r for r in ROLES if r in per_predator]].sum(axis=1)
    assert all(abs(s - 1) < 1e-9 or s == 0 for s in sums)
    assert len(pd.read_csv(made / "lesion.csv")) == len(METHODS)


def test_a_mixed_version_comparison_is_flagged_above_the_tables(sweep, tmp_path, capsys):
    mixed = tmp_path / "mixed"
    shutil.copytree(sweep, mixed, symlinks=True)
    (cone,) = [p for p in mixed.iterdir() if p.name.endswith("_cone_team2_seed0")]
    summary = json.loads((cone / "summary.json").read_text())
    summary["versions"] = {**summary["versions"], "mujoco": "4.1.0-other", "numpy": "9.9.9"}
    (cone / "summary.json").write_text(json.dumps(summary))
    assert main([str(mixed), "--out", str(tmp_path / "rep"), "--no-behaviour"]) == 0
    err = capsys.readouterr().err
    assert "warning: version drift: mujoco" in err and "4.1.0-other (1 runs)" in err and "numpy" in err
    text = (tmp_path / "rep" / "report.md").read_text()
    assert text.index("**Version drift.**") < text.index("## Runs")
    line = next(x for x in text.splitlines() if x.startswith("- mujoco:"))
    assert f"4.1.0-other: 1 run (`{cone.name}`)" in line and "3 runs" in line
    clean = tmp_path / "clean"
    assert main([str(sweep), "--out", str(clean), "--no-behaviour"]) == 0
    assert "Version drift" not in (clean / "report.md").read_text()
