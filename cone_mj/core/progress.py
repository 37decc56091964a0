"""Progress on stderr, with tqdm: the runner's generation bar and the report's long loops; silent off a terminal.

tqdm hides itself when its stream is not a terminal (`disable=None`), so logs and CI get no carriage returns.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable

_GENERATIONS = "gen {n}/{total} [{bar:24}] | {desc} | "


def duration(seconds: float) -> str:
    """12s, 4m05s, 1h02m."""
    if seconds != seconds or seconds == float("inf"):
        return "?"
    s = int(round(seconds))
    if s < 60:
        return f"{s}s"
    if s < 3600:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s // 3600}h{(s % 3600) // 60:02d}m"


def spoken(seconds: float) -> str:
    """'40 s', '35 min', '2 h 10 min': a duration as the docs and commit messages write it."""
    if seconds != seconds or seconds == float("inf") or seconds < 0:
        return "unknown"
    if seconds < 60:
        return f"{seconds:.0f} s"
    minutes = round(seconds / 60)
    return f"{minutes // 60} h {minutes % 60} min" if minutes >= 60 else f"{minutes} min"


def bar(items: Iterable, desc: str) -> Iterable:
    """`items` wrapped in a tqdm bar on stderr that goes away when done (hidden when stderr is not a terminal)."""
    from tqdm import tqdm

    return tqdm(items, desc=desc, leave=False, disable=None)


class Progress:
    """The runner's one-line bar (generation, best fitness, evaluations/s, ETA): `update(...)` after each
    generation, `close()` at the end; `enabled=None` shows it on a terminal only."""

    def __init__(self, total: int, done: int = 0, stream=None, enabled: bool | None = None):
        from tqdm import tqdm

        self.total = total
        self._bar = tqdm(total=total, initial=done, file=sys.stderr if stream is None else stream,
                         disable=None if enabled is None else not enabled, ascii="-#", mininterval=0,
                         bar_format=_GENERATIONS + "ETA {remaining}", desc="best - | - eval/s")  # fmt: skip

    def update(self, done: int, best: float | None, evals_per_second: float | None,
               run_best: float | None = None) -> None:
        """After generation `done - 1`: its best fitness, the run's best so far, evaluations/s."""
        if self._bar.disable:
            return
        text = f"best {best:.4g}" if best is not None else "best -"
        if run_best is not None:
            text += f" (run {run_best:.4g})"
        rate = evals_per_second
        text += f" | {rate:.1f} eval/s" if rate is not None and rate == rate else " | - eval/s"
        if done >= self.total:
            self._bar.bar_format = _GENERATIONS + "took {elapsed}"
        self._bar.set_description_str(text, refresh=False)
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        self._bar.close()
