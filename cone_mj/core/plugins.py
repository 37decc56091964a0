"""Entry points of other packages (methods, task families): each loaded once, and one that does not import is
one logged line naming it and its distribution, then skipped, so a broken plugin never stops cone_mj."""

from __future__ import annotations

import importlib.metadata
import logging
from collections.abc import Iterator

from cone_mj.core.checks import one_line


def entry_points(group: str, log: logging.Logger) -> Iterator[tuple[str, object]]:
    """(where, the loaded object) for each entry point of `group`; `where` names it for the caller's
    messages."""
    for ep in importlib.metadata.entry_points(group=group):
        dist = f"{ep.dist.name} {ep.dist.version}" if ep.dist is not None else "an unknown distribution"
        where = f"entry point {ep.name} = {ep.value} of {dist} ({group})"
        try:
            obj = ep.load()
        except Exception as e:  # the package's own import error: told, not raised
            log.warning("%s is skipped: it does not load: %s: %s", where, type(e).__name__, one_line(e))
            continue
        yield where, obj
