"""The leaderboard from small synthetic run folders (the smoke sweep's runs copied with chosen seeds, scores
and settings): its rows, an IQM computed by hand, the baselines, an outside run's budget, byte-identical
output when regenerated, and bad input in one line."""

import json
import shlex
import shutil

import numpy as np
import pandas as pd
import pytest
import yaml

from cone_mj.analysis import leaderboard
from cone_mj.analysis.leaderboard import PROG, main

CAPTURES = (0.0, 10.0, 20.0, 30.0, 100.0)  # cne's held-out capture on seeds 0-4: IQM (10 + 20 + 30) / 3 = 20


def _copy(run, dest, config=None, test=None, **summary):
    """A copy of a run with its config.yaml and summary.json (and its `test`) updated."""
    shutil.copytree(run, dest)
    c = yaml.safe_load((dest / "config.yaml").read_text())
    (dest / "config.yaml").write_text(yaml.safe_dump({**c, **(config or {})}))
    s = json.loads((dest / "summary.json").read_text())
    s.update(summary)
    s["test"].update(test or {})
    (dest / "summary.json").write_text(json.dumps(s))
    return dest


@pytest.fixture(scope="module")
def folders(sweep, tmp_path_factory):
    """runs/: cne on seeds 0-4 (2 workers, half an hour each), ccga and mesp (focal: its config names no
    credit) on seed 0, mesp with credit=participations (the default), an outside run `ippo` with a budget of
    environment steps; again/: a repeat of cne seed 0."""
    root = tmp_path_factory.mktemp("board")
    runs, again = root / "runs", root / "again"
    by = {
        m: next(p for p in sweep.iterdir() if p.name.endswith(f"_{m}_team2_seed0"))
        for m in ("cne", "ccga", "mesp", "cone")
    }
    for seed, capture in enumerate(CAPTURES):
        test = {"capture_fitness": capture, "lifetimes_with_capture": seed}
        _copy(
            by["cne"], runs / f"cne_team2_seed{seed}", {"seed": seed, "workers": 2}, test, wall_seconds=1800.0
        )
    _copy(by["ccga"], runs / "ccga_team2_seed0")
    method = yaml.safe_load((by["mesp"] / "config.yaml").read_text())["method"]
    # a config that names no credit (written before participations became MESP's default) used focal
    _copy(by["mesp"], runs / "mesp_team2_seed0", {"method": {**method, "params": {}}})
    credit = {**method, "params": {"credit": "participations"}}
    _copy(by["mesp"], runs / "mesp-credit_team2_seed0", {"method": credit}, {"capture_fitness": 7.5})
    outside = {"kind": "rl", "budget": 200000, "budget_unit": "environment steps", "reference_method": "cne"}
    ippo = {"name": "ippo", "population_size": None, "params": {}}
    _copy(
        by["cone"], runs / "ippo_team2_seed0", {"method": ippo, "outside": outside}, {"capture_fitness": 3.0}
    )
    _copy(by["cne"], again / "cne_team2_seed0", {"workers": 2})
    return runs, again


@pytest.fixture(scope="module")
def board(folders):
    return leaderboard.build([str(f) for f in folders], ["smoke-team2"], {"smoke-team2": ("cmaes", "ippo")})


def test_the_rows_are_one_per_method_and_setting_with_the_baselines_and_the_missing(board):
    (task,) = board["tasks"]
    assert task["task"] == "smoke-team2" and task["team_type"] == 2
    assert task["settings"] == "generations=2, iterations=20"  # what every run shares is the caption
    rows = {r["entry"]: r for r in task["rows"]}
    assert sorted(rows) == sorted(
        ["cne", "ccga", "mesp (credit=focal)", "mesp", "ippo", "heuristic", "random", "cmaes"]
    )
    assert rows["cmaes"]["status"] == "not run yet" and task["rows"][-1]["entry"] == "cmaes"  # ippo has a run
    assert rows["heuristic"]["status"] == rows["random"]["status"] == "baseline"
    assert rows["heuristic"]["seeds"] == rows["random"]["seeds"] == rows["cne"]["seeds"] == "0-4"
    assert rows["heuristic"]["n"] == 5 and rows["heuristic"]["compute"] is None
    ranked = [r for r in task["rows"] if r["status"] != "not run yet"]
    assert [r["rank"] for r in ranked] == list(range(1, len(ranked) + 1))
    assert [r["iqm"] for r in ranked] == sorted((r["iqm"] for r in ranked), reverse=True)


def test_the_iqm_mean_and_sd_are_the_hand_computed_ones(board):
    cne = next(r for r in board["tasks"][0]["rows"] if r["entry"] == "cne")
    assert cne["iqm"] == pytest.approx(20.0) and cne["n"] == 5
    assert cne["iqm_low"] <= 20.0 <= cne["iqm_high"] and cne["iqm_high"] <= 100.0
    assert cne["mean"] == pytest.approx(32.0) and cne["sd"] == pytest.approx(np.std(CAPTURES, ddof=1))
    assert (cne["lifetimes_with_capture"], cne["lifetimes"]) == (0 + 1 + 2 + 3 + 4, 50)
    assert cne["core_hours"] == pytest.approx(1.0) and cne["core_hours_total"] == pytest.approx(5.0)
    assert cne["cores_recorded"] and cne["compute_unit"] == "team evaluations" and cne["compute"] > 0


def test_an_outside_run_counts_its_own_budget_and_a_repeat_is_left_out(board, folders):
    ippo = next(r for r in board["tasks"][0]["rows"] if r["entry"] == "ippo")
    assert (ippo["compute"], ippo["compute_unit"], ippo["status"]) == (
        200000.0,
        "environment steps",
        "outside",
    )
    assert ippo["reference_method"] == "cne" and ippo["iqm"] == 3.0 and ippo["iqm_low"] is None  # one seed
    (left,) = board["left_out"]
    assert left["count"] == 1 and left["runs"].endswith("again") and left["why"].endswith(f"{folders[0]}")


def test_a_long_command_is_quoted_over_lines_a_shell_reads_as_the_same_words():
    words = ["python", "-m", "cone_mj.analysis.leaderboard", *(f"docs/results/{n}/runs" for n in "abcdefgh")]
    command = shlex.join([*words, "my runs", "--out", "docs/results/leaderboard"])
    text = leaderboard._wrapped(command)
    lines = text.split("\n")
    assert len(lines) > 1 and all(len(line) <= 100 for line in lines), text
    assert lines[-1].endswith("--out docs/results/leaderboard")  # a flag keeps its value
    assert shlex.split(text.replace("\\\n", " ")) == shlex.split(command)
    assert leaderboard._wrapped("python -m x --out y") == "python -m x --out y"


def test_the_files_are_written_and_regenerate_byte_identical(folders, tmp_path, capsys):
    out = tmp_path / "lb"
    argv = [*map(str, folders), "--tasks", "smoke-team2", "--out", str(out)]
    assert main(argv) == 0
    first = {f: (out / f).read_bytes() for f in leaderboard.FILES}
    assert main(argv) == 0
    assert {f: (out / f).read_bytes() for f in leaderboard.FILES} == first
    text = first["README.md"].decode()
    command = f"{PROG} {folders[0]} {folders[1]} --tasks smoke-team2 --out {out}"
    assert json.loads(first["leaderboard.json"])["command"] == command  # the README's, maybe over two lines
    assert f"```bash\n{command}\n```" in text.replace(" \\\n    ", " ")
    assert "| cne | 20.00 [" in text and "| **heuristic** |" in text and "| cmaes | not run yet |" not in text
    csv = pd.read_csv(out / "leaderboard.csv")
    assert list(csv.columns) == list(leaderboard.COLUMNS) and len(csv) == 7  # smoke plans no cmaes row
    assert json.loads(first["leaderboard.json"])["tasks"][0]["rows"][0]["entry"] == csv["entry"][0]
    assert not any(p.name.startswith(".lb") for p in tmp_path.iterdir())  # no scratch directory left
    (out / "campaign.yaml").write_text("experiments: {}\n")  # the campaign and its runs live beside it
    (out / "runs").mkdir()
    assert main(argv) == 0
    assert (out / "campaign.yaml").read_text() == "experiments: {}\n" and (out / "runs").is_dir()


def _one_line_exit_2(capsys, argv, needle, out):
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{PROG}: error: ") and err.count("\n") == 1 and needle in err
    assert not out.exists() and not any(p.name.startswith(f".{out.name}") for p in out.parent.iterdir())


def test_bad_input_is_one_line_and_writes_nothing(folders, tmp_path, capsys):
    out = tmp_path / "lb"
    empty = tmp_path / "empty"
    empty.mkdir()
    _one_line_exit_2(capsys, [str(empty), "--out", str(out)], f"{empty}: no cone_mj run directories", out)
    need = "--tasks lab-team9 is not allowed: choose from smoke-team2 (the tasks of the runs given)"
    _one_line_exit_2(capsys, [str(folders[0]), "--tasks", "lab-team9", "--out", str(out)], need, out)
    need = "hold none of the leaderboard's tasks (lab-team2, lab-val3, search-team2)"
    _one_line_exit_2(capsys, [str(folders[0]), "--out", str(out)], need, out)
    out.write_text("not a leaderboard")
    capsys.readouterr()
    assert main([str(folders[0]), "--out", str(out)]) == 2
    assert (
        capsys.readouterr().err
        == f"{PROG}: error: --out {out}: it exists and is not a leaderboard's directory\n"
    )
    assert out.read_text() == "not a leaderboard"


def test_an_ippo_run_at_its_defaults_is_labelled_by_its_name_alone():
    """IPPO's config.yaml records every PPO keyword; at the defaults the trainer runs with, its row is `ippo`,
    and only what differs from them names a setting."""
    from cone_mj.analysis.leaderboard_tables import settings
    from cone_mj.core.outside_presets import IPPO_PPO

    ppo = {**IPPO_PPO, "learning_rate": 0.0003, "net_arch": [64, 64]}
    config = {
        "method": {"name": "ippo", "params": {"worlds": 32, "ppo": ppo, "threads": 1}},
        "protocol": {"name": "lab", "generations": 50},
    }
    assert settings(config) == {}
    config["method"]["params"]["ppo"] = {**ppo, "n_steps": 128}
    assert list(settings(config)) == ["ppo"]
