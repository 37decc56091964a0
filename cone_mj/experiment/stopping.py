"""Stopping a run from outside: SIGTERM (`kill`, a scheduler's stop) is taken as Ctrl-C, so the run stops the
same way and prints the same resume= line."""

from __future__ import annotations

import signal


class Terminated(KeyboardInterrupt):
    """SIGTERM (`kill`, a scheduler's stop) taken as Ctrl-C: the run stops as it would and says how to resume."""

    code = 128 + signal.SIGTERM


def on_sigterm(signum, frame):
    raise Terminated()


def word(e: BaseException) -> str:
    return "terminated (SIGTERM)" if isinstance(e, Terminated) else "interrupted"
