"""A progress bar for the report's long steps: tqdm when installed and stderr is a terminal, else nothing."""

from __future__ import annotations

from collections.abc import Iterable


def bar(items: Iterable, desc: str) -> Iterable:
    """`items` wrapped in a tqdm bar on stderr (tqdm hides itself when stderr is not a terminal)."""
    try:
        from tqdm import tqdm
    except ImportError:
        return items
    return tqdm(items, desc=desc, leave=False, disable=None)
