"""Stopping a run from outside: SIGTERM (`kill`, a scheduler's stop) is taken as Ctrl-C, so the run stops the
same way and prints the same resume= line, a command pasteable into a shell as printed (any path)."""

from __future__ import annotations

import shlex
import signal

from cone_mj.experiment.errors import PROG


class Terminated(KeyboardInterrupt):
    """SIGTERM (`kill`, a scheduler's stop) taken as Ctrl-C: the run stops as it would and says how to
    resume."""

    code = 128 + signal.SIGTERM


class Stopped(SystemExit):
    """A job stopped by SIGINT or SIGTERM, its line printed: what it wrote is kept (a sweep continues from
    it)."""


def on_sigterm(signum, frame):
    raise Terminated()


def word(e: BaseException) -> str:
    return "terminated (SIGTERM)" if isinstance(e, Terminated) else "interrupted"


def code(e: BaseException) -> int:
    return getattr(e, "code", 128 + signal.SIGINT)


def resume_command(path) -> str:
    """`cone-mj resume=<path>`, quoted for a POSIX shell when the path needs it (spaces, quotes,
    non-ASCII)."""
    return f"{PROG} {shlex.quote(f'resume={path}')}"


def continue_line(e: BaseException, path) -> str:
    """The line an interrupted run or sweep ends with: what stopped it and the one command that continues
    it."""
    return f"{PROG}: {word(e)}; continue with: {resume_command(path)}"


def unstarted_line(e: BaseException) -> str:
    """The line of a command stopped before its run wrote anything: nothing to continue."""
    return f"{PROG}: {word(e)} before the run wrote anything; nothing was kept (run the command again)"
