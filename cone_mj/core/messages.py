"""The one-line messages the programs print on stderr: `<prog>: error: ...` and `<prog>: warning: ...`.

One home for their shape, so every program (cone-mj, cone-mj-report, cone_mj.play, ...) says them alike and a
test or a reader finds them by one name. Each line is flushed at once: it must show before a long run goes on.
"""

from __future__ import annotations

import sys

PROG = "cone-mj"


def error(message: str, prog: str = PROG) -> None:
    """Print `<prog>: error: <message>` on stderr (one line: the caller exits with its code)."""
    print(f"{prog}: error: {message}", file=sys.stderr, flush=True)


def warning(message: str, prog: str = PROG) -> None:
    """Print `<prog>: warning: <message>` on stderr (one line: the program goes on)."""
    print(f"{prog}: warning: {message}", file=sys.stderr, flush=True)
