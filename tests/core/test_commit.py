"""core/commit.py reads the commit a checkout is at from its .git files, without running git: checked here
against real git (the test may run git; the library may not) on a loose branch, packed refs, a detached HEAD,
a worktree (a .git file and commondir), a symbolic ref through another, and outside any repository."""

import shutil
import subprocess

import pytest

from cone_mj.core.commit import source_commit

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="needs git to make the repositories")


def _git(repo, *args) -> str:
    cmd = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false"]
    return subprocess.run([*cmd, *args], capture_output=True, text=True, check=True).stdout.strip()


@pytest.fixture
def repo(tmp_path):
    """A repository on branch main with two commits and a source folder a few levels down."""
    root = tmp_path / "repo"
    (root / "pkg" / "sub").mkdir(parents=True)
    _git(root, "init", "-q", "-b", "main")
    for n in (1, 2):
        (root / "pkg" / "sub" / "f.py").write_text(f"x = {n}\n")
        _git(root, "add", ".")
        _git(root, "commit", "-q", "-m", f"c{n}")
    return root


def _head(repo) -> str:
    return _git(repo, "rev-parse", "HEAD")


def test_a_branch_is_followed_from_head_through_its_loose_ref(repo):
    assert source_commit(repo / "pkg" / "sub") == _head(repo) and source_commit(repo) == _head(repo)


def test_packed_refs_give_the_branch_when_no_loose_ref_is_left(repo):
    _git(repo, "tag", "-a", "v1", "-m", "v1", "HEAD~1")  # an annotated tag: a '^' peeled line in packed-refs
    _git(repo, "pack-refs", "--all")
    assert not (repo / ".git" / "refs" / "heads" / "main").exists()
    assert "^" in (repo / ".git" / "packed-refs").read_text()
    assert source_commit(repo / "pkg") == _head(repo)


def test_a_detached_head_is_the_commit_itself(repo):
    _git(repo, "checkout", "-q", "--detach", "HEAD~1")
    assert source_commit(repo / "pkg") == _head(repo) == _git(repo, "rev-parse", "main~1")


def test_a_worktree_reads_its_own_head_and_the_shared_refs(repo, tmp_path):
    _git(repo, "branch", "other", "HEAD~1")
    _git(repo, "pack-refs", "--all")
    tree = tmp_path / "tree"
    _git(repo, "worktree", "add", "-q", str(tree), "other")
    assert (tree / ".git").is_file()
    assert source_commit(tree / "pkg" / "sub") == _head(tree) != _head(repo)
    assert source_commit(repo / "pkg") == _head(repo)
    (tree / "pkg" / "sub" / "f.py").write_text("x = 3\n")
    _git(tree, "commit", "-q", "-am", "c3")  # a loose ref in the shared refs/ now
    assert source_commit(tree / "pkg") == _head(tree)


def test_a_symbolic_ref_through_another_is_followed(repo):
    _git(repo, "symbolic-ref", "refs/heads/alias", "refs/heads/main")
    _git(repo, "symbolic-ref", "HEAD", "refs/heads/alias")
    assert source_commit(repo) == _head(repo)


def test_no_commit_outside_a_repository_or_before_the_first_commit(tmp_path):
    assert source_commit(tmp_path) is None
    empty = tmp_path / "empty"
    empty.mkdir()
    _git(empty, "init", "-q", "-b", "main")
    assert source_commit(empty) is None


def test_a_sha256_repository_gives_its_longer_hash(tmp_path):
    root = tmp_path / "repo256"
    root.mkdir()
    try:
        _git(root, "init", "-q", "-b", "main", "--object-format=sha256")
    except subprocess.CalledProcessError:
        pytest.skip("this git cannot make a SHA-256 repository")
    (root / "f").write_text("x\n")
    _git(root, "add", ".")
    _git(root, "commit", "-q", "-m", "c")
    assert len(_head(root)) == 64 and source_commit(root) == _head(root)


def test_within_a_test_the_commit_a_run_records_holds_still(repo):
    """tests/conftest.py: a commit made to the checkout while a test runs (a campaign queue committing to it)
    does not reach what the test's runs record, so a run and its resume agree; this module's own import of
    source_commit is the library function itself and sees the new commit."""
    from cone_mj.core import commit

    first = commit.source_commit(repo / "pkg")
    (repo / "pkg" / "g.py").write_text("y = 1\n")
    _git(repo, "add", ".")
    _git(repo, "commit", "-q", "-m", "a queue's commit")
    assert commit.source_commit(repo / "pkg") == first != _head(repo) == source_commit(repo / "pkg")
