"""A campaign's queue with git: each pinned commit's worktree made before the queue starts, and with
`--commit` each collected run committed as it lands (its folder alone, its held-out figures in the message),
so a campaign whose machines do not outlive their sessions loses no finished run to a session that ends before
someone commits.

    python tools/campaign.py docs/results/<campaign>/campaign.yaml --work DIR [--commit] [the queue's options]

cone_mj never runs git (docs/experiments.md, "Campaigns that outlive a session"): this script is where a
campaign does, around the library's queue (`python -m cone_mj.campaign.queue`, whose options it passes on).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from cone_mj.campaign import queue
from cone_mj.campaign.collect import collected_line
from cone_mj.campaign.spec_file import WORKTREE_PREFIX, SpecError
from cone_mj.core import messages
from cone_mj.core.checks import one_line

PROG = "python tools/campaign.py"


def _git(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], check=check, capture_output=True, text=True)


def repository(path: Path) -> Path | None:
    """The root of the git work tree holding `path`, None when it is in none."""
    out = _git("-C", str(path), "rev-parse", "--show-toplevel", check=False)
    return Path(out.stdout.strip()) if out.returncode == 0 and out.stdout.strip() else None


def worktree(repo: Path, work: Path, commit: str) -> Path:
    """A worktree of `commit` under work/ (made once), so edits to the checkout never reach a running job."""
    sha = _git("-C", str(repo), "rev-parse", "--short=7", commit, check=False).stdout.strip()
    if not sha:
        raise SpecError(f"commit={commit!r} is not allowed: it is not a commit of {repo}")
    path = work / f"{WORKTREE_PREFIX}{sha}"
    if not path.is_dir():
        try:
            _git("-C", str(repo), "worktree", "add", "--detach", str(path), sha)
        except subprocess.CalledProcessError as e:
            raise SpecError(f"commit={commit!r}: no worktree made: {one_line(e.stderr or e)}") from None
    return path


def commit(run: Path, text: str) -> str:
    """Commit the run's folder, and nothing else the index holds, with `text`; one line saying what happened
    (a failure, e.g. another git command holding the index, leaves the run collected, to commit by hand)."""
    repo = repository(run)
    if repo is None:
        return f"{run}: not committed: it is in no git repository"
    try:
        path = str(run.resolve().relative_to(repo.resolve()))
        _git("-C", str(repo), "add", "--", path)
        _git("-C", str(repo), "commit", "-q", "-m", text, "--", path)
        sha = _git("-C", str(repo), "rev-parse", "--short", "HEAD").stdout.strip()
    except subprocess.CalledProcessError as e:
        return f"{run}: not committed: {one_line(e.stderr or e.stdout or e)}; commit it by hand"
    except (OSError, ValueError) as e:
        return f"{run}: not committed: {one_line(e)}; commit it by hand"
    return f"{run}: committed as {sha}"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog=PROG,
        description=__doc__.split("\n\n")[0],
        epilog="Every other option is the queue's: python -m cone_mj.campaign.queue --help",
    )
    p.add_argument("spec", help="the campaign's campaign.yaml (its runs/ folder sits beside it)")
    p.add_argument("--work", required=True, help="where the run directories, worktrees and logs go")
    p.add_argument(
        "--commit",
        action="store_true",
        help="commit each collected run (its folder alone) with its held-out figures in the message",
    )
    args, rest = p.parse_known_args(argv)
    folder, work = Path(args.spec).resolve().parent, Path(args.work).resolve()
    if args.commit and repository(folder) is None:
        messages.error(f"--commit is not allowed here: {folder} is in no git repository", PROG)
        return 2

    def then(run: Path, experiment: str) -> str:
        return f"commit {commit(run, collected_line(folder.name, experiment, run))}"

    return queue.main(
        [args.spec, "--work", args.work, *rest],
        code=lambda c: worktree(folder, work, c),
        then=then if args.commit else None,
    )


if __name__ == "__main__":
    sys.exit(main())
