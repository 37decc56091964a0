"""tools/campaign.py, where a campaign runs git: the pinned commits' worktrees made before the queue starts,
and with --commit each collected run committed alone with its held-out figures; refusals in one line."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

from cone_mj import rundir
from cone_mj.campaign import collect
from cone_mj.campaign.collect import collected_line
from tests.campaign.test_queue import PINNED, SPEC, fake_run, fake_worktree

TOOL = Path(__file__).resolve().parents[2] / "tools" / "campaign.py"


@pytest.fixture(scope="module")
def tool():
    spec = importlib.util.spec_from_file_location("tools_campaign", TOOL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def git_env(monkeypatch):
    for k in ("GIT_AUTHOR_NAME", "GIT_COMMITTER_NAME"):
        monkeypatch.setenv(k, "test")
    for k in ("GIT_AUTHOR_EMAIL", "GIT_COMMITTER_EMAIL"):
        monkeypatch.setenv(k, "test@example.com")


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True, text=True).stdout


def _repo(path: Path) -> Path:
    path.mkdir(parents=True, exist_ok=True)
    _git(path, "init", "-q")
    _git(path, "add", ".")
    _git(path, "commit", "-q", "--allow-empty", "-m", "start")
    return path


def test_the_script_runs_as_a_script():
    res = subprocess.run([sys.executable, str(TOOL), "--help"], capture_output=True, text=True)
    assert res.returncode == 0 and "--commit" in res.stdout and "cone_mj.campaign.queue --help" in res.stdout


def test_commit_commits_each_collected_run_alone_with_its_figures(tool, git_env, tmp_path, capsys):
    """--commit: a collected run lands in its own commit (its folder only, whatever else is staged), and the
    message gives its held-out figures; outside a git repository --commit is one line and runs nothing."""
    repo = tmp_path / "repo"
    spec = repo / "docs" / "results" / "tiny" / "campaign.yaml"
    spec.parent.mkdir(parents=True)
    spec.write_text(
        SPEC.replace("methods: [cne, ccga]", "methods: [cne]").replace("seeds: [0, 1]", "seeds: [0]")
    )
    _repo(repo)
    (repo / "notes.txt").write_text("staged, not the run's\n")
    _git(repo, "add", "notes.txt")
    work = tmp_path / "work"
    done = fake_run(work / "sweep" / "0_cne_team2_seed0", "cne", 0, 1, finished=True)
    test = {
        "lifetimes": 10,
        "capture_fitness": 39.6,
        "capture_fitness_sd": 39.857,
        "lifetimes_with_capture": 6,
    }
    (done / rundir.SUMMARY).write_text(json.dumps({"complete": True, "test": test, "wall_seconds": 5160.0}))
    for f in (rundir.VERSIONS, rundir.BEST_TEAM):
        (done / f).write_text("{}")
    assert tool.main([str(spec), "--work", str(work), "--commit"]) == 0
    out = capsys.readouterr().out
    assert "commit " in out and "committed as" in out, out
    assert _git(repo, "log", "-1", "--format=%s").strip() == (
        "tiny campaign tiny: cne_team2_seed0 collected (held-out capture 39.6 +- 39.86, 6 of 10 lifetimes; "
        "wall 1 h 26 min)"
    )
    files = _git(repo, "show", "--name-only", "--format=", "HEAD").split()
    assert files and all(f.startswith("docs/results/tiny/runs/tiny/cne_team2_seed0/") for f in files), files
    # still staged, not committed
    assert _git(repo, "diff", "--cached", "--name-only").split() == ["notes.txt"]
    outside = tmp_path / "outside" / "campaign.yaml"
    outside.parent.mkdir()
    outside.write_text(spec.read_text())
    assert tool.main([str(outside), "--work", str(tmp_path / "w2"), "--commit"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--commit is not allowed here" in err and "in no git repository" in err, (
        err
    )
    assert not (tmp_path / "w2").exists()


def test_a_commit_that_git_refuses_is_one_line_and_leaves_the_run_collected(tool, tmp_path):
    repo = tmp_path / "repo"
    run = repo / "runs" / "x" / "cne_team2_seed0"
    run.mkdir(parents=True)
    (run / rundir.SUMMARY).write_text("{")  # cut short: the message leaves the figures out
    _git(repo, "init", "-q")
    (repo / ".git" / "index.lock").write_text("")  # another git command holds the index
    assert collected_line("c", "x", run) == "c campaign x: cne_team2_seed0 collected"
    line = tool.commit(run, "c campaign x: cne_team2_seed0 collected")
    assert line.startswith(f"{run}: not committed: ") and line.endswith("commit it by hand"), line
    assert "\n" not in line and (run / rundir.SUMMARY).is_file()
    assert tool.commit(tmp_path / "elsewhere", "m").endswith("it is in no git repository")


def test_a_pinned_commits_worktree_is_made_and_its_jobs_run_from_it(
    tool, git_env, tmp_path, monkeypatch, capsys
):
    """The spec's commit: the script makes its worktree under --work as src-<sha> (once) and the job imports
    cone_mj from there; a commit the repository does not have is one line and runs nothing."""
    repo = fake_worktree(tmp_path / "repo")  # a repository whose cone_mj only says where it was imported from
    spec = repo / "campaign.yaml"
    _repo(repo)
    sha = _git(repo, "rev-parse", "--short=7", "HEAD").strip()
    spec.write_text(PINNED.replace("abc1234", sha))
    work = tmp_path / "work"
    monkeypatch.setattr(collect, "collect", lambda dirs, dest: ([], []))
    assert tool.main([str(spec), "--work", str(work), "--lanes", "1"]) == 0
    marker = work / "tiny" / "cne_team2_seed0" / "imported_from"
    assert marker.is_file(), capsys.readouterr()
    assert Path(marker.read_text()).resolve() == (work / f"src-{sha}" / "cone_mj" / "__main__.py").resolve()
    spec.write_text(PINNED.replace("abc1234", "nope"))
    assert tool.main([str(spec), "--work", str(tmp_path / "w2"), "--lanes", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "commit='nope' is not allowed: it is not a commit of" in err, err
    assert not (tmp_path / "w2" / "tiny").exists()
