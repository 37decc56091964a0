"""The git commit a source checkout is at, read from its .git files (the library runs no git): HEAD, a
symbolic ref resolved through refs/ or packed-refs, a worktree's .git file and commondir."""

from __future__ import annotations

import re
from pathlib import Path

_HASH = re.compile(r"[0-9a-f]{40}([0-9a-f]{24})?")  # SHA-1, or SHA-256 in a repository made with it
_DEPTH = 5  # symbolic refs followed at most (git's own limit is higher; a loop ends here)


def source_commit(start: str | Path) -> str | None:
    """The commit checked out in the git repository holding `start` (its nearest ancestor with a .git), or
    None outside a repository or when its refs cannot be read (e.g. the reftable format)."""
    git_dir = _git_dir(Path(start).resolve())
    if git_dir is None:
        return None
    common = _common_dir(git_dir)
    head = _read(git_dir / "HEAD")
    for _ in range(_DEPTH):
        if head is None or _HASH.fullmatch(head):
            return head
        if not head.startswith("ref:"):
            return None
        ref = head[4:].strip()
        head = _read(git_dir / ref) or _read(common / ref) or _packed(common, ref)
    return None


def _git_dir(start: Path) -> Path | None:
    """The git directory of the repository holding `start`: `.git` itself, or where a `.git` file points."""
    for folder in (start, *start.parents):
        dot_git = folder / ".git"
        if dot_git.is_dir():
            return dot_git
        if dot_git.is_file():  # a worktree or submodule: "gitdir: <path>", relative to the file's folder
            text = _read(dot_git) or ""
            return (folder / text[7:].strip()).resolve() if text.startswith("gitdir:") else None
    return None


def _common_dir(git_dir: Path) -> Path:
    """Where the shared refs live: a worktree's git directory names it in `commondir`; else the git directory
    itself."""
    common = _read(git_dir / "commondir")
    return (git_dir / common).resolve() if common else git_dir


def _packed(common: Path, ref: str) -> str | None:
    """The hash `ref` has in packed-refs ('<hash> <ref>' lines; '#' headers and '^' peeled tags skipped)."""
    for row in (_read(common / "packed-refs") or "").splitlines():
        if row[:1] not in ("#", "^") and row.endswith(" " + ref):
            return row.split(" ", 1)[0]
    return None


def _read(path: Path) -> str | None:
    """A small git file's text, stripped, or None when it cannot be read."""
    try:
        return path.read_text().strip()
    except (OSError, UnicodeDecodeError):
        return None
