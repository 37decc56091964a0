"""The campaign queue: each job's state from the spec, the committed runs and the work directory (done,
collect, resume the furthest interrupted run, new), bad specs in one line, and one real job run and
collected."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cone_mj import rundir
from cone_mj.campaign import collect, lanes
from cone_mj.campaign import queue as cq
from cone_mj.campaign.spec_file import expand, read_spec, states
from cone_mj.experiment.cli import compose
from cone_mj.resolve.config_schema import to_plain

SPEC = """
experiments:
  tiny:
    overrides: [protocol=smoke, protocol.generations=1, render=false]
    methods: [cne, ccga]
    seeds: [0, 1]
"""


def fake_run(d: Path, method: str, seed: int, generations_done: int = 0, finished: bool = False) -> Path:
    """A run directory as the runner leaves it: config.yaml, metrics rows, summary.json when finished."""
    d.mkdir(parents=True)
    config = to_plain(
        compose(["protocol=smoke", "protocol.generations=1", f"method={method}", f"seed={seed}"])
    )
    rundir.write_config(d, config)
    (d / rundir.METRICS).write_text("generation\n" + "".join(f"{g}\n" for g in range(generations_done)))
    if finished:
        (d / rundir.SUMMARY).write_text(json.dumps({"complete": True}))
    return d


def test_each_job_is_done_collected_resumed_or_new(tmp_path):
    spec = tmp_path / "campaign.yaml"
    spec.write_text(SPEC)
    runs, work = tmp_path / "runs", tmp_path / "work"
    jobs = expand(read_spec(spec))
    assert [j.name for j in jobs] == [
        "cne_team2_seed0",
        "ccga_team2_seed0",
        "cne_team2_seed1",
        "ccga_team2_seed1",
    ]
    (runs / "tiny" / "cne_team2_seed0").mkdir(parents=True)
    (runs / "tiny" / "cne_team2_seed0" / rundir.SUMMARY).write_text("{}")
    finished = fake_run(work / "old-sweep" / "3_ccga_team2_seed0", "ccga", 0, 1, finished=True)
    fake_run(work / "a" / "0_cne_team2_seed1", "cne", 1, 2)
    furthest = fake_run(work / "b" / "1_cne_team2_seed1", "cne", 1, 5)
    # a worktree's
    fake_run(work / "src-abc1234" / "docs" / "x" / "ccga_team2_seed1", "ccga", 1, 1, finished=True)
    # damaged: not a run
    fake_run(work / "c" / "other", "ccga", 1, 0).joinpath(rundir.CONFIG).write_text("a: [")
    got = [(j.name, state, d) for j, state, d in states(jobs, runs, work)]
    assert got == [
        ("cne_team2_seed0", "done", runs / "tiny" / "cne_team2_seed0"),
        ("ccga_team2_seed0", "collect", finished),
        ("cne_team2_seed1", "resume", furthest),
        ("ccga_team2_seed1", "new", work / "tiny" / "ccga_team2_seed1"),
    ]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("experiments: []", "it needs a mapping 'experiments:"),
        (
            "experiments: {a: {overrides: [], methods: [cne]}}",
            "experiment 'a' needs overrides, methods, seeds",
        ),
        ("experiments: {a: {overrides: [], methods: [cne], seeds: [-1]}}", "seeds=[-1] is not allowed"),
        ("experiments: {a: {overrides: [], methods: [cne], seeds: [0], gens: 3}}", "experiment 'a' needs"),
        ("experiments: {a: {overrides: [x], methods: [cne], seeds: [0]", "tiny.yaml: while parsing"),
        (
            "experiments: {a: {overrides: [protocol=nope], methods: [cne], seeds: [0]}}",
            "protocol=nope is not allowed",
        ),
    ],
)
def test_a_bad_spec_is_one_line_and_runs_nothing(tmp_path, capsys, text, message):
    (tmp_path / "tiny.yaml").write_text(text)
    code = cq.main([str(tmp_path / "tiny.yaml"), "--work", str(tmp_path / "work")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "work").exists()


def test_bad_options_are_one_line(tmp_path, capsys):
    (tmp_path / "campaign.yaml").write_text(SPEC)
    (tmp_path / "afile").write_text("")
    for args, message in (
        (["--work", str(tmp_path / "w"), "--lanes", "0"], "--lanes=0 is not allowed"),
        (["--work", str(tmp_path / "afile")], "is a file, not a directory"),
    ):
        code = cq.main([str(tmp_path / "campaign.yaml"), *args])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and message in err, err


def test_one_job_runs_and_is_collected_then_the_campaign_is_done(tmp_path, capsys):
    spec = tmp_path / "campaign.yaml"
    spec.write_text(
        SPEC.replace("methods: [cne, ccga]", "methods: [cne]").replace("seeds: [0, 1]", "seeds: [0]")
    )
    work = tmp_path / "work"
    assert cq.main([str(spec), "--work", str(work), "--lanes", "1"]) == 0
    out = capsys.readouterr().out
    assert "tiny/cne_team2_seed0 ended with exit code 0" in out, out
    committed = tmp_path / "runs" / "tiny" / "cne_team2_seed0"
    assert (committed / rundir.SUMMARY).is_file() and not (committed / rundir.CHECKPOINT).exists()
    assert (work / "tiny" / "cne_team2_seed0" / rundir.METRICS).is_file() and (work / "logs").is_dir()
    assert cq.main([str(spec), "--work", str(work), "--dry-run"]) == 0
    assert "1 of 1 done" in capsys.readouterr().out


def test_a_finished_run_that_cannot_be_collected_is_one_line_and_the_queue_goes_on(tmp_path, capsys):
    spec = tmp_path / "campaign.yaml"
    spec.write_text(
        SPEC.replace("methods: [cne, ccga]", "methods: [cne]").replace("seeds: [0, 1]", "seeds: [0]")
    )
    done = fake_run(tmp_path / "work" / "old" / "cne_team2_seed0", "cne", 0, 1, finished=True)
    for name in ("best_team.npz", "versions.json"):
        (done / name).write_text("x")
    # a half-copied folder of another run, no summary
    partial = tmp_path / "runs" / "tiny" / "cne_team2_seed0"
    partial.mkdir(parents=True)
    (partial / "config.yaml").write_text("other: 1\n")
    assert cq.main([str(spec), "--work", str(tmp_path / "work"), "--lanes", "1"]) == 0
    lines = [
        line for line in capsys.readouterr().out.splitlines() if "collect" in line and "not collected" in line
    ]
    assert len(lines) == 1 and "already holds another run" in lines[0], lines


def test_the_lanes_share_one_queue_so_a_long_job_does_not_hold_back_the_next(tmp_path, monkeypatch, capsys):
    """Two lanes, the first job slow: the other lane takes the three short ones (a split of the jobs between
    the lanes up front would leave the third behind the slow one)."""
    import threading

    spec = tmp_path / "campaign.yaml"
    spec.write_text(SPEC)  # cne and ccga, seeds 0 and 1: four new jobs
    short_done, ran = threading.Semaphore(0), []

    def fake_call(cmd, env, log, q):
        name = next(a for a in cmd if a.startswith("hydra.run.dir=")).rsplit("/", 1)[1]
        ran.append((name, threading.current_thread().name))
        if name == "cne_team2_seed0":  # the first job, slow: it ends only once the three others have
            assert all(short_done.acquire(timeout=10) for _ in range(3)), "the short jobs waited behind it"
        else:
            short_done.release()
        return 0

    monkeypatch.setattr(lanes, "_call", fake_call)
    monkeypatch.setattr(collect, "collect", lambda dirs, dest: ([], []))
    assert cq.main([str(spec), "--work", str(tmp_path / "work"), "--lanes", "2"]) == 0
    slow_lane = dict(ran)["cne_team2_seed0"]
    assert [n for n, lane in ran if lane == slow_lane] == ["cne_team2_seed0"]
    assert sorted(n for n, _ in ran) == [
        "ccga_team2_seed0",
        "ccga_team2_seed1",
        "cne_team2_seed0",
        "cne_team2_seed1",
    ]


def test_two_queues_on_one_work_directory_run_each_job_once(tmp_path, monkeypatch, capsys):
    """Two queues started on the same --work (a second session, or a second terminal): a job one of them holds
    is skipped by the other, and a job that finished meanwhile is collected, not run again."""
    import threading
    import time

    spec = tmp_path / "campaign.yaml"
    spec.write_text(SPEC)  # four new jobs
    work, ran = tmp_path / "work", []
    # the first two jobs overlap, one in each queue, however slow the host
    both_running = threading.Barrier(2)

    def run_stub(cmd, env, log, q):
        arg = dict(a.split("=", 1) for a in cmd if "=" in a)
        ran.append(Path(arg["hydra.run.dir"]).name)
        if len(ran) <= 2:
            both_running.wait(timeout=20)
        time.sleep(0.3)
        fake_run(Path(arg["hydra.run.dir"]), arg["method"], int(arg["seed"]), 1, finished=True)
        return 0

    monkeypatch.setattr(lanes, "_call", run_stub)
    monkeypatch.setattr(collect, "collect", lambda dirs, dest: ([], []))
    queues = [
        threading.Thread(target=cq.main, args=([str(spec), "--work", str(work), "--lanes", "1"],))
        for _ in range(2)
    ]
    for q in queues:
        q.start()
    for q in queues:
        q.join()
    assert sorted(ran) == ["ccga_team2_seed0", "ccga_team2_seed1", "cne_team2_seed0", "cne_team2_seed1"], ran
    assert "skipped: another queue on this --work runs it" in capsys.readouterr().out


PINNED = SPEC.replace("methods: [cne, ccga]", "methods: [cne]").replace(
    "seeds: [0, 1]", "seeds: [0]\n    commit: abc1234"
)


def fake_worktree(path: Path) -> Path:
    """A worktree whose cone_mj only writes, into the run directory, which file it was imported from."""
    (path / "cone_mj").mkdir(parents=True)
    (path / "cone_mj" / "__init__.py").write_text("")
    (path / "cone_mj" / "__main__.py").write_text(
        "import pathlib, sys\n"
        "out = pathlib.Path(next(a for a in sys.argv if a.startswith('hydra.run.dir=')).split('=', 1)[1])\n"
        "out.mkdir(parents=True)\n"
        "(out / 'imported_from').write_text(__file__)\n"
    )
    return path


@pytest.mark.parametrize("where", ["work", "code"])
def test_a_job_runs_the_code_of_its_commit_not_the_checkout_it_is_started_from(
    tmp_path, monkeypatch, capsys, where
):
    """A spec's `commit:` pins a job's code: the job's process imports cone_mj from that commit's worktree
    (under --work as src-<commit>, or the --code COMMIT=DIR given) even when the queue starts from the
    checkout (where `python -m` puts the working directory first on sys.path)."""
    import cone_mj

    spec = tmp_path / "campaign.yaml"
    spec.write_text(PINNED)
    worktree = fake_worktree(tmp_path / "work" / "src-abc1234" if where == "work" else tmp_path / "elsewhere")
    code = [] if where == "work" else ["--code", f"abc1234={worktree}"]
    monkeypatch.setattr(collect, "collect", lambda dirs, dest: ([], []))
    monkeypatch.chdir(Path(cone_mj.__file__).resolve().parents[1])  # the checkout, as HOW.md starts the queue
    assert cq.main([str(spec), "--work", str(tmp_path / "work"), "--lanes", "1", *code]) == 0
    marker = tmp_path / "work" / "tiny" / "cne_team2_seed0" / "imported_from"
    assert marker.is_file(), capsys.readouterr().out
    assert Path(marker.read_text()).resolve() == (worktree / "cone_mj" / "__main__.py").resolve()


def test_a_pinned_commit_without_its_worktree_is_one_line_naming_it_and_runs_nothing(tmp_path, capsys):
    """The queue runs no git: a missing worktree is refused in one line naming it and the tools/ command that
    makes it; --dry-run needs none; a malformed --code is one line too."""
    spec = tmp_path / "campaign.yaml"
    spec.write_text(PINNED)
    work = tmp_path / "work"
    assert cq.main([str(spec), "--work", str(work), "--lanes", "1"]) == 2
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and out == "", (out, err)
    assert f"commit abc1234 has no worktree: {work / 'src-abc1234'} is missing" in err, err
    assert f"python tools/campaign.py {spec} --work {work} makes it" in err, err
    assert not (work / "tiny").exists()
    assert cq.main([str(spec), "--work", str(work), "--dry-run"]) == 0
    assert "new      tiny/cne_team2_seed0" in capsys.readouterr().out
    assert cq.main([str(spec), "--work", str(work), "--code", "abc1234"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--code=abc1234 is not allowed: it must be COMMIT=DIR" in err, err


def test_a_pinned_jobs_key_is_composed_from_its_commits_conf(tmp_path, capsys):
    """A pinned job runs its commit's conf/, so its key is that conf's: a finished MESP run under --work from
    before participations became MESP's default (its config names no credit) is the job's to collect where the
    worktree's conf/ says so; with this checkout's conf it would be another job's, and this one new."""
    import shutil

    from cone_mj.core.paths import conf_dir

    spec = tmp_path / "campaign.yaml"
    spec.write_text(PINNED.replace("methods: [cne]", "methods: [mesp]"))
    work = tmp_path / "work"
    worktree = fake_worktree(work / "src-abc1234")
    run = fake_run(work / "tiny" / "mesp_team2_seed0", "mesp", 0, 1, finished=True)
    config = rundir.read_config(run)
    config["method"]["params"] = {}  # as the commit's conf/method/mesp.yaml composed it
    (run / rundir.CONFIG).unlink()
    rundir.write_config(run, config)
    argv = [str(spec), "--work", str(work), "--dry-run"]
    assert cq.main(argv) == 0
    assert "new      tiny/mesp_team2_seed0" in capsys.readouterr().out  # the worktree has no conf/
    shutil.copytree(conf_dir(), worktree / "conf")
    (worktree / "conf" / "method" / "mesp.yaml").write_text("name: mesp\npopulation_size: null\nparams: {}\n")
    assert cq.main(argv) == 0
    out = capsys.readouterr().out
    assert "collect  tiny/mesp_team2_seed0" in out, out
