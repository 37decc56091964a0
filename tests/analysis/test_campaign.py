"""Committed campaigns: runs collected into docs/results/<campaign>/runs/ read back as the same frames; a run
missing a file or repeated is left out in one line and the report is written for the rest."""

import shutil

import pandas as pd
import pytest

from cone_mj.analysis.report import main as report
from cone_mj.analysis.results import load_runs
from cone_mj.campaign import collect

WHERE = ("run", "sweep", "path")  # columns that name where a run lies, not what it is


def _frames(runs):
    out = {}
    for name in ("runs", "generations", "populations"):
        f = getattr(runs, name).drop(columns=[c for c in WHERE if c in getattr(runs, name)])
        sort = [c for c in ("method", "generation", "population") if c in f]
        out[name] = f.sort_values(sort).reset_index(drop=True)
    return out


@pytest.fixture(scope="module")
def collected(sweep, tmp_path_factory):
    into = tmp_path_factory.mktemp("campaign") / "runs" / "smoke"
    assert collect.main([str(sweep), "--into", str(into)]) == 0
    return into


def test_the_committed_layout_round_trips(sweep, collected):
    names = sorted(p.name for p in collected.iterdir())
    assert names == ["ccga_team2_seed0", "cne_team2_seed0", "cone_team2_seed0", "mesp_team2_seed0"]
    for run in collected.iterdir():
        kept = sorted(str(p.relative_to(run)) for p in run.rglob("*") if p.is_file())
        assert kept == sorted(collect.KEPT)  # no checkpoint, no lock, no Hydra log
    a, b = _frames(load_runs(sweep)), _frames(load_runs(collected))
    for name in a:
        pd.testing.assert_frame_equal(a[name], b[name], check_dtype=False)


def test_collecting_again_is_a_no_op_and_another_run_under_a_name_is_refused(sweep, collected, capsys):
    assert collect.main([str(sweep), "--into", str(collected)]) == 0
    out = capsys.readouterr()
    assert "0 collected, 4 skipped" in out.out and out.err.count("already collected") == 4
    other = collected.parent / "other"
    shutil.copytree(collected, other)
    (other / "cne_team2_seed0" / "metrics.csv").write_text("changed\n")
    assert collect.main([str(sweep), "--into", str(other)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "already holds another run" in err and "cne_team2_seed0" in err


def test_an_unfinished_run_is_skipped_by_collect(sweep, tmp_path, capsys):
    src = tmp_path / "sweep"
    shutil.copytree(sweep, src)
    (run,) = [p for p in src.iterdir() if p.name.endswith("_mesp_team2_seed0")]
    (run / "summary.json").unlink()
    assert collect.main([str(src), "--into", str(tmp_path / "into")]) == 0
    out = capsys.readouterr()
    assert "3 collected, 1 skipped" in out.out and "no summary.json" in out.err


def test_a_run_missing_a_file_or_repeated_is_left_out_in_one_line(collected, tmp_path, capsys):
    camp = tmp_path / "camp"
    shutil.copytree(collected, camp / "a")
    shutil.copytree(collected / "cone_team2_seed0", camp / "b" / "cone_team2_seed0")  # the same run twice
    (camp / "a" / "mesp_team2_seed0" / "metrics.csv").unlink()  # a finished run missing a file
    (camp / "a" / "ccga_team2_seed0" / "best_team.npz").unlink()  # replayable no more: only the roles skip it
    assert report([str(camp), "--out", str(tmp_path / "rep"), "--no-baselines"]) == 0
    err = [x for x in capsys.readouterr().err.splitlines() if "left out" in x]
    assert len(err) == 2
    assert "mesp_team2_seed0: it lacks metrics.csv" in err[0]
    assert (
        "b/cone_team2_seed0: the same method, task and seed as" in err[1] and "a/cone_team2_seed0" in err[1]
    )
    text = (tmp_path / "rep" / "report.md").read_text()
    assert text.index("**Left out of this report**") < text.index("## Runs")
    runs = pd.read_csv(tmp_path / "rep" / "runs.csv")
    assert sorted(runs["method"]) == ["ccga", "cne", "cone"]
    assert "no best_team.npz to replay): `ccga_team2_seed0`" in text


def test_runs_rebuilt_from_a_reports_tidy_csvs_read_back_as_the_same_frames(sweep, tmp_path, capsys):
    rep = tmp_path / "rep"
    assert report([str(sweep), "--out", str(rep), "--no-baselines", "--no-behaviour"]) == 0
    into = tmp_path / "rebuilt"
    assert collect.main(["--from-tidy", str(rep), "--into", str(into)]) == 0
    assert "4 collected" in capsys.readouterr().out
    for run in into.iterdir():
        assert (run / "RECONSTRUCTED.md").is_file() and not (run / "best_team.npz").exists()
    a, b = _frames(load_runs(sweep)), _frames(load_runs(into))
    for name in a:
        # render=false is not in tidy data (summary.json's render block, None then, replaces it): no result
        # depends on it
        cols = [c for c in a[name].columns if c in b[name].columns]
        assert set(a[name].columns) - set(cols) <= {"render"}
        pd.testing.assert_frame_equal(a[name][cols], b[name][cols], check_dtype=False)
    assert collect.main(["--from-tidy", str(rep), "--into", str(into)]) == 2  # never over an existing run
    assert "already exists" in capsys.readouterr().err
    assert collect.main(["--into", str(into)]) == 2
    assert "either run or sweep directories or --from-tidy" in capsys.readouterr().err


def test_a_run_whose_process_still_holds_it_is_not_collected(sweep, tmp_path, capsys):
    from cone_mj import rundir

    (run,) = [p for p in sweep.iterdir() if p.name.endswith("_cne_team2_seed0")]
    import subprocess
    import sys

    hold = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time\nfrom cone_mj import rundir\n"
            "with rundir.lock(sys.argv[1]):\n    print('locked', flush=True)\n    time.sleep(60)\n",
            str(run),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert hold.stdout.readline().strip() == "locked"
        assert collect.main([str(run), "--into", str(tmp_path / "into")]) == 0
        out = capsys.readouterr()
        assert "0 collected, 1 skipped" in out.out and "still running" in out.err
    finally:
        hold.kill()
        hold.wait()
    assert rundir.LOCK not in collect.KEPT


def test_runs_that_differ_only_in_a_protocol_setting_are_two_data_sets_not_repeats(
    collected, tmp_path, capsys
):
    """Without overrides.yaml (runs rebuilt from tidy CSVs) protocol.generations must still split 3 from 2
    generations, which would otherwise pool (or be left out as repeats); a run not given a key shows its
    value."""
    import yaml

    camp = tmp_path / "camp"
    shutil.copytree(collected, camp / "short")
    for name in ("cone_team2_seed0", "cne_team2_seed0"):
        longer = camp / "long" / name
        shutil.copytree(collected / name, longer)
        config = yaml.safe_load((longer / "config.yaml").read_text())
        config["protocol"]["generations"] += 1
        (longer / "config.yaml").write_text(yaml.safe_dump(config))
    for overrides in camp.glob("*/*/.hydra/overrides.yaml"):
        overrides.unlink()
    runs = load_runs(camp)
    assert "protocol.generations" in runs.overrides
    assert sorted(runs.runs["protocol.generations"]) == [2, 2, 2, 2, 3, 3]
    assert sorted(runs.generations.drop_duplicates("path")["protocol.generations"]) == [2, 2, 2, 2, 3, 3]
    assert report([str(camp), "--out", str(tmp_path / "rep"), "--no-baselines", "--no-behaviour"]) == 0
    assert "left out" not in capsys.readouterr().err
    stats = pd.read_csv(tmp_path / "rep" / "stats_fig14_test_capture_fitness.csv")
    assert sorted(stats.loc[stats["method"] == "cone", "protocol.generations"]) == [2, 3]
    tests = pd.read_csv(tmp_path / "rep" / "tests_fig14_test_capture_fitness.csv")
    assert len(tests) == 6 + 1  # the four methods' pairs at 2 generations, cne-cone at 3
    # nothing varies there: no new key
    assert "protocol.generations" not in load_runs(camp / "short").overrides


def _lab_and_longer(collected, camp):
    """camp/h3 and camp/lab each with a copy of cone_team2_seed0, h3's config with one more generation (as
    H3)."""
    import yaml

    given, plain = camp / "h3" / "cone_team2_seed0", camp / "lab" / "cone_team2_seed0"
    shutil.copytree(collected / "cone_team2_seed0", given)
    shutil.copytree(collected / "cone_team2_seed0", plain)
    config = yaml.safe_load((given / "config.yaml").read_text())
    config["protocol"]["generations"] += 1
    (given / "config.yaml").write_text(yaml.safe_dump(config))
    return given, plain


def test_a_key_given_to_some_runs_reads_each_other_runs_config_value(collected, tmp_path, capsys):
    """H3 gives protocol.generations=150 on its command line and the lab runs do not: theirs reads 50 (it read
    as missing, so CONE at 150 generations was a repeat of CONE at 50 of the same seed and was left out)."""
    import yaml

    given, plain = _lab_and_longer(collected, tmp_path / "camp")
    for run, more in ((given, ["protocol.generations=3"]), (plain, [])):
        hydra = run / ".hydra" / "overrides.yaml"
        kept = [o for o in yaml.safe_load(hydra.read_text()) if "generations" not in o]
        hydra.write_text(yaml.safe_dump(kept + more))
    camp = tmp_path / "camp"
    runs = load_runs(camp)
    assert sorted(runs.runs["protocol.generations"]) == [2, 3]
    assert report([str(camp), "--out", str(tmp_path / "rep"), "--no-baselines", "--no-behaviour"]) == 0
    assert "left out" not in capsys.readouterr().err
    stats = pd.read_csv(tmp_path / "rep" / "stats_fig14_test_capture_fitness.csv")
    assert sorted(stats["protocol.generations"]) == [2, 3]


def test_two_experiments_runs_of_one_name_are_two_rows_in_the_regulation_role_and_lesion_tables(
    collected, tmp_path
):
    """H1, H3 and the lab comparison each hold a cone_team2_seed0: keyed by name, the tables merged (or
    dropped) them; now each is its own row and the means are per data set."""
    camp = tmp_path / "camp"
    _lab_and_longer(collected, camp)
    assert report([str(camp), "--out", str(tmp_path / "rep"), "--no-baselines"]) == 0
    rep = tmp_path / "rep"
    regulation = pd.read_csv(rep / "regulation.csv")
    assert sorted(regulation["protocol.generations"]) == [2, 3] and len(regulation) == 2
    assert regulation["generations"].tolist() == [2, 2]  # each run's own metrics, not the two summed
    roles, lesion = pd.read_csv(rep / "roles.csv"), pd.read_csv(rep / "lesion.csv")
    assert roles["path"].nunique() == 2 and len(lesion) == 2
    for name in ("roles_by_method.csv", "lesion_by_method.csv"):
        means = pd.read_csv(rep / name)
        assert sorted(means["protocol.generations"]) == [2, 3] and set(means["task_tag"]) == {"team2"}


def test_keys_that_change_no_result_never_split_the_data_sets(collected):
    """render, resume, eval.* and hydra.* that differ between runs (one shown, one not) are not data sets."""
    from cone_mj.analysis.sections import context_keys

    runs = load_runs(collected)
    for key in ("render", "resume", "eval.workers", "hydra.job.name", "protocol.iterations"):
        runs.runs[key] = [f"{key}-{i}" for i in range(len(runs.runs))]
        runs.overrides += [] if key in runs.overrides else [key]
    assert context_keys(runs) == ["protocol.iterations"]  # a setting of the protocol does split them


def test_the_report_names_runs_relative_to_the_working_directory(collected, tmp_path, monkeypatch):
    """Made from a repository's root, the tidy CSVs name each run by its path in the repository, so a
    committed report is the same on every machine; runs outside the working directory keep their path as
    found."""
    root = tmp_path / "repo"  # its own copy: other tests add folders beside the shared one
    shutil.copytree(collected, root / "runs" / "smoke")
    monkeypatch.chdir(root)
    assert report(["runs", "--out", str(tmp_path / "rep"), "--no-baselines", "--no-behaviour"]) == 0
    paths = set(pd.read_csv(tmp_path / "rep" / "runs.csv")["path"])
    assert paths == {f"runs/smoke/{p.name}" for p in collected.iterdir()}, paths
    regulation = pd.read_csv(tmp_path / "rep" / "regulation.csv")
    assert list(regulation["path"]) == ["runs/smoke/cone_team2_seed0"]
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    assert (
        report([str(root / "runs"), "--out", str(tmp_path / "rep2"), "--no-baselines", "--no-behaviour"]) == 0
    )
    assert all(p.startswith(str(root)) for p in pd.read_csv(tmp_path / "rep2" / "runs.csv")["path"])


def test_a_tidy_row_that_names_no_credit_is_rebuilt_as_focal(sweep, tmp_path, capsys):
    """A runs.csv written before MESP's and CONE's credit became participations has no credit column: its
    rebuilt runs name no credit and read as focal, not as today's conf/method default; a row that names its
    credit keeps it."""
    from cone_mj.analysis.identity import method_param
    from cone_mj.analysis.run_frames import run_config

    rep = tmp_path / "rep"
    assert report([str(sweep), "--out", str(rep), "--no-baselines", "--no-behaviour"]) == 0
    runs = pd.read_csv(rep / "runs.csv")
    named = runs.set_index("method")["method.params.credit"]
    assert (named["mesp"], named["cone"], named["ccga"]) == ("participations", "participations", "focal")
    into, old = tmp_path / "rebuilt", tmp_path / "old"
    assert collect.main(["--from-tidy", str(rep), "--into", str(into)]) == 0
    old.mkdir()
    for f in rep.glob("*.csv"):
        shutil.copy(f, old / f.name)
    runs.drop(columns=["method.params.credit"]).to_csv(old / "runs.csv", index=False)
    assert collect.main(["--from-tidy", str(old), "--into", str(tmp_path / "rebuilt-old")]) == 0
    configs = {c["method"]["name"]: c for c in map(run_config, (tmp_path / "rebuilt-old").iterdir())}
    assert all(c["method"]["params"] == {} for c in configs.values())  # as the run's config was then
    assert {m: method_param(c, "credit") for m, c in configs.items()} == {
        "cne": None,
        "ccga": "focal",
        "mesp": "focal",
        "cone": "focal",
    }
    now = load_runs(into).runs.set_index("method")["method.params.credit"]
    assert now["mesp"] == now["cone"] == "participations" and now["ccga"] == "focal"
