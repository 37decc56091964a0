"""`python -m cone_mj.campaign.judge`: each experiment with a verdict block judged on a report's runs.csv, its
baselines matched by held-out lifetimes, the rivals of `against` from another folder, the Bonferroni families
and the equivalence margin from the campaign file; bad input (a family or margin missing) in one line."""

import pandas as pd
import pytest

from cone_mj.campaign.judge import main, rows_of

SPEC = """
experiments:
  h2:
    overrides: [task=validation, task.task_id=3, protocol=lab]
    methods: [cne, cone]
    seeds: [0, 1, 2]
    verdict: {question: "does CONE lead?", focus: cone, family: {methods: 1, baselines: 4},
              margin: {test_capture_fitness: 10, test_fitness: 10}}
  h3:
    overrides: [protocol=lab, protocol.generations=150]
    methods: [cone]
    seeds: [0, 1, 2]
    verdict: {question: "does CONE at 150 beat the 50s?", against: lab, family: {methods: 2, baselines: 1},
              margin: {test_capture_fitness: 10, test_fitness: 10}}
  h1:
    overrides: [protocol=search]
    methods: [cne, cone]
    seeds: [0, 1, 2]
    verdict: {question: "does CONE lead in search?", family: {methods: 1, baselines: 2},
              margin: {test_capture_fitness: 10, test_fitness: 10}}
"""


def _run(folder, method, tag, seed, value, gens=50, protocol="lab", wall=3600.0):
    return {
        "run": f"{method}_{tag}_seed{seed}",
        "method": method,
        "task_tag": tag,
        "protocol": protocol,
        "seed": seed,
        "protocol.generations": gens,
        "complete": True,
        "path": f"/c/runs/{folder}/{method}_{tag}_seed{seed}",
        "test_capture_fitness": value,
        "wall_seconds": wall,
    }


def _baseline(kind, tag, seed, value, gens=50):
    return {
        "run": f"{kind}_{tag}_seed{seed}",
        "method": kind,
        "task_tag": tag,
        "protocol": "lab",
        "seed": seed,
        "protocol.generations": gens,
        "complete": True,
        "path": None,
        "test_capture_fitness": value,
    }


@pytest.fixture
def report(tmp_path):
    rows = [_run("h2", "cne", "val3", s, v) for s, v in enumerate([40.0, 45, 38])]
    rows += [_run("h2", "cone", "val3", s, v) for s, v in enumerate([0.0, 1, 0])]
    rows += [_run("lab", m, "team2", s, v) for m in ("cne", "cone") for s, v in enumerate([100.0, 110, 105])]
    rows += [_run("h3", "cone", "team2", s, v, 150, wall=3 * 3600.0) for s, v in enumerate([150.0, 162, 154])]
    rows += [
        _run("h1", m, "team2", s, v, protocol="search", wall=w)
        for m, vs, w in (("cone", [10.0, 30, 20], 7200.0), ("cne", [15.0, 25, 18], 3600.0))
        for s, v in enumerate(vs)
    ]
    base = [_baseline(k, "val3", s, v) for k, v in (("heuristic", 19.0), ("random", 0.0)) for s in range(3)]
    base += [_baseline("heuristic", "team2", s, 70.0) for s in range(3)]
    base += [_baseline("heuristic", "team2", s, 71.0, 150) for s in range(3)]
    out = tmp_path / "report"
    out.mkdir()
    # as cone-mj-report writes them: runs and baselines
    pd.DataFrame(rows).to_csv(out / "runs.csv", index=False)
    pd.DataFrame(base).to_csv(out / "baselines.csv", index=False)
    regulation = [
        {
            "run": r["run"],
            "path": r["path"],
            "method": "cone",
            "seed": r["seed"],
            "generations": 50,
            "gst_first": 0.1,
            "gst_last": 0.2 + r["seed"],
            "sst_first": 0.1,
            "sst_last": 0.05,
            "generations_with_pairs": 3,
            "generations_recombining": 1,
            "recombinations": 2,
            "test_capture_fitness": r["test_capture_fitness"],
        }
        for r in rows
        if r["method"] == "cone"
    ]
    pd.DataFrame(regulation).to_csv(out / "regulation.csv", index=False)
    (tmp_path / "campaign.yaml").write_text(SPEC)
    return out


def test_each_hypothesis_is_judged_and_written(report, capsys):
    assert main([str(report.parent / "campaign.yaml"), "--report", str(report)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("h2: refuted: cone is significantly below cne")
    assert out[1].startswith("h3: supported: cone is significantly above cne [lab] (Welch p = ")
    # the rivals' CONE at 50 generations, named apart from the focus, and paired with it: the same seeds and
    # starts
    assert "cone [lab] (paired t over 3 shared starts runs, p = " in out[1]
    assert out[2].startswith("h1: undecided: cone is not significantly different from cne (Welch p = ")
    assert "not equivalent within +-10: TOST p = " in out[2]
    table = pd.read_csv(report / "verdicts.csv")
    assert list(table["verdict"]) == ["refuted", "supported", "undecided"]
    assert list(table["hours_per_seed"]) == [2.0, 3.0 + 2.0, 3.0]  # the compared methods' median runs
    assert list(table["runs"]) == [6, 3, 6] and list(table["core_hours"]) == [6.0, 9.0, 9.0]  # what each took
    n = table["seeds_needed"].iloc[2]
    assert n > 3 and f"Cost of that run: {n:.0f} seeds x 3.00 h" in (report / "verdicts.md").read_text()
    text = (report / "verdicts.md").read_text()
    assert "## h2: does CONE lead?" in text and "## h3: does CONE at 150 beat the 50s?" in text
    # h2's baselines: its stated family
    assert "| cone | heuristic | 4 |" in text and "| cne | random | 4 |" in text
    h2, h3, h1 = text.split("\n## ")[1:]
    assert "Compute so far: 3 complete runs, 9.0 core-hours" in h3
    assert "| series | mean | sd | n | iqm | iqm_low | iqm_high | shapiro_p | ks_p |" in h2
    assert h1.count("| cone_team2_seed") == 3 and "| cone_val3_seed" not in h1  # each folder's own CONE runs
    assert h2.count("| cone_val3_seed") == 3 and "| 2.2 |" in h2  # seed 2's gst_last
    assert h3.count("| cone_team2_seed") == 3 and "| 150 |" in h3


def test_another_value_is_judged_beside_the_capture_verdicts_not_over_them(report, capsys):
    """--value test_fitness (the training fitness held out, which still orders methods whose capture is all 0,
    as in H1) writes verdicts_test_fitness.*; the capture verdicts.md, written first, stays as it was."""
    for name in ("runs.csv", "baselines.csv"):
        frame = pd.read_csv(report / name)
        flipped = frame["method"].eq("cone") & frame["path"].astype(str).str.contains("/h2/")
        frame.assign(test_fitness=frame["test_capture_fitness"].where(~flipped, 100.0)).to_csv(
            report / name, index=False
        )
    spec = str(report.parent / "campaign.yaml")
    assert main([spec, "--report", str(report)]) == 0
    capture = (report / "verdicts.md").read_text()
    capsys.readouterr()
    assert main([spec, "--report", str(report), "--value", "test_fitness"]) == 0
    assert capsys.readouterr().out.startswith("h2: supported: cone is significantly above cne")
    assert (
        report / "verdicts.md"
    ).read_text() == capture and "**refuted: cone is significantly below cne" in capture
    assert pd.read_csv(report / "verdicts.csv")["verdict"].iloc[0] == "refuted"
    assert pd.read_csv(report / "verdicts_test_fitness.csv")["verdict"].iloc[0] == "supported"
    assert (
        (report / "verdicts_test_fitness.md").read_text().startswith("# Verdicts (test_fitness of each run's")
    )


def test_the_family_table_holds_the_rivals_among_themselves(report, capsys):
    """Three methods make three pairs: a stated family of one is refused in one line, one of three holds
    them."""
    runs = pd.read_csv(report / "runs.csv")
    extra = runs[(runs["path"].str.contains("/h2/")) & (runs["method"] == "cne")].assign(method="mesp")
    extra["path"] = extra["path"].str.replace("cne_", "mesp_")
    pd.concat([runs, extra]).to_csv(report / "runs.csv", index=False)
    spec = report.parent / "campaign.yaml"
    assert main([str(spec), "--report", str(report)]) == 2
    err = capsys.readouterr().err
    assert (
        "experiment 'h2': verdict family.methods=1 is smaller than the 3 comparisons the verdict makes" in err
    )
    assert len(err.strip().splitlines()) == 1 and not (report / "verdicts.md").exists()
    spec.write_text(
        spec.read_text().replace("family: {methods: 1, baselines: 4}", "family: {methods: 3, baselines: 6}")
    )
    assert main([str(spec), "--report", str(report)]) == 0
    h2 = (report / "verdicts.md").read_text().split("\n## ")[1]
    # the whole family, as the paper tabulates
    assert "| cne | mesp | 3 |" in h2 and "| cone | mesp | 3 |" in h2


def test_against_a_list_of_folders_takes_each_folders_rivals(report, capsys):
    """E4's `against: [lab-team2, e1-participations]`: the rivals of both folders, each series named with its
    folder, the focus paired with each folder's own CONE by seed."""
    spec = report.parent / "campaign.yaml"
    old, new = "against: lab, family: {methods: 2", "against: [lab, h1], family: {methods: 4"
    text = spec.read_text().replace(old, new)
    spec.write_text(text)
    assert main([str(spec), "--report", str(report)]) == 0
    h3 = capsys.readouterr().out.splitlines()[1]
    for rival in ("cne [lab]", "cone [lab] (paired t", "cone [h1]", "cne [h1]"):
        assert rival in h3
    assert "| cone | cone [h1] | 4 |" in (report / "verdicts.md").read_text()


def test_baselines_are_matched_by_their_held_out_lifetimes(report):
    runs = pd.concat(
        [pd.read_csv(report / "runs.csv"), pd.read_csv(report / "baselines.csv")], ignore_index=True
    )
    h2, h3 = rows_of(runs, "h2"), rows_of(runs, "h3")
    assert sorted(h2.loc[h2["path"].isna(), "method"]) == ["heuristic"] * 3 + ["random"] * 3
    # the 150-generation data set's
    assert list(h3.loc[h3["path"].isna(), "test_capture_fitness"]) == [71.0] * 3


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        (
            "experiments: {a: {overrides: [], methods: [cne], seeds: [0], verdict: [cone]}}",
            "verdict=['cone'] is not allowed",
        ),
        ("experiments: {a: {overrides: [], methods: [cne], seeds: [0]}}", "no experiment of"),
        (
            "experiments: {a: {overrides: [], methods: [cne, cone], seeds: [0], verdict: {focus: conee}}}",
            "verdict focus='conee' is not allowed: it must be one of its methods (cne, cone)",
        ),
        (
            "experiments: {a: {overrides: [], methods: [cone], seeds: [0], verdict: {against: nowhere, "
            "family: {methods: 1, baselines: 1}, margin: {test_capture_fitness: 10, test_fitness: 10}}}}",
            "against='nowhere' has no runs in the report",
        ),
        (
            "experiments: {a: {overrides: [], methods: [cone], seeds: [0], "
            "verdict: {against: [lab, nowhere], family: {methods: 1, baselines: 1}, "
            "margin: {test_capture_fitness: 10, test_fitness: 10}}}}",
            "against='nowhere' has no runs in the report",
        ),
        (
            "experiments: {a: {overrides: [], methods: [cone], seeds: [0], verdict: {against: [lab, 3]}}}",
            "is not allowed: question and focus are strings, against a folder or a list of them",
        ),
        (
            "experiments: {a: {overrides: [], methods: [cone], seeds: [0], verdict: {against: []}}}",
            "is not allowed: question and focus are strings, against a folder or a list of them",
        ),
        (
            "experiments: {a: {overrides: [], methods: [cone], seeds: [0], "
            "verdict: {margin: {test_capture_fitness: 10, test_fitness: 10}}}}",
            "experiment 'a': its verdict has no family.methods (verdict: {family: {methods: N, baselines: M}",
        ),
        (
            "experiments: {a: {overrides: [], methods: [cone], seeds: [0], "
            "verdict: {family: {methods: 3, baselines: 2}}}}",
            "experiment 'a': its verdict has no margin for test_capture_fitness "
            "(verdict: {margin: {test_capture_fitness: m}",
        ),
        (
            "experiments: {a: {overrides: [], methods: [cone], seeds: [0], verdict: {family: {methods: 0}}}}",
            "verdict family={'methods': 0} is not allowed: a mapping of methods, baselines to integers > 0",
        ),
    ],
)
def test_bad_input_is_one_line_exit_2(report, tmp_path, capsys, spec, message):
    (tmp_path / "bad.yaml").write_text(spec)
    assert main([str(tmp_path / "bad.yaml"), "--report", str(report)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not (report / "verdicts.md").exists()


def test_a_folder_without_runs_csv_is_one_line(report, tmp_path, capsys):
    assert main([str(report.parent / "campaign.yaml"), "--report", str(tmp_path)]) == 2
    assert "no runs.csv there" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "is not a report's table: No columns to parse"),
        ("a,b\n1,2\n", "is not a cone-mj-report table: it lacks method, path"),
        (None, "is cut short (it does not end with a line break)"),
    ],
)
def test_an_empty_foreign_or_cut_runs_csv_is_one_line(report, capsys, text, message):
    path = report / "runs.csv"
    path.write_text(path.read_text()[:700] if text is None else text)
    assert main([str(report.parent / "campaign.yaml"), "--report", str(report)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not (report / "verdicts.md").exists()
