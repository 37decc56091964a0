"""Progress on stderr, with tqdm: the runner's generation bar and the report's long loops.

tqdm hides itself when its stream is not a terminal (`disable=None`), so logs and CI get no carriage returns;
off a terminal (Slurm, nohup, a pipe) the runner writes plain lines to its log instead (`Progress(log=...)`):
one per generation, at most one every LOG_SECONDS, with the generation, best fitness and ETA.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable

LOG_SECONDS = (
    10.0  # off a terminal: a line per generation, but at most one this often (the first and last always)
)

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
    """`items` wrapped in a tqdm bar on stderr that goes away when done (hidden when stderr is not a
    terminal)."""
    from tqdm import tqdm

    return tqdm(items, desc=desc, leave=False, disable=None)


class Progress:
    """The runner's one-line bar (generation, best fitness, evaluations/s, ETA): `update(...)` after each
    generation, `close()` at the end; `enabled=None` shows it on a terminal only, and then, when the bar is
    hidden, writes `cone-mj: gen 3/50 | best ... | ETA 4m05s` lines to `log` (if given: the run's log,
    stdout), one per generation and at most one every `log_seconds`; `enabled=False`: neither."""

    def __init__(
        self,
        total: int,
        done: int = 0,
        stream=None,
        enabled: bool | None = None,
        log=None,
        log_seconds: float = LOG_SECONDS,
        clock=time.monotonic,
    ):
        from tqdm import tqdm

        self.total = total
        self._bar = tqdm(
            total=total,
            initial=done,
            file=sys.stderr if stream is None else stream,
            disable=None if enabled is None else not enabled,
            ascii="-#",
            mininterval=0,
            bar_format=_GENERATIONS + "ETA {remaining}",
            desc="best - | - eval/s",
        )
        self._log = log if enabled is None and self._bar.disable else None
        self._clock, self._log_seconds = clock, log_seconds
        self._start, self._initial, self._logged = clock(), done, None

    def update(
        self, done: int, best: float | None, evals_per_second: float | None, run_best: float | None = None
    ) -> None:
        """After generation `done - 1`: its best fitness, the run's best so far, evaluations/s."""
        if self._log is not None:
            self._line(done, best, evals_per_second, run_best)
        if self._bar.disable:
            return
        text = _status(best, evals_per_second, run_best)
        if done >= self.total:
            self._bar.bar_format = _GENERATIONS + "took {elapsed}"
        self._bar.set_description_str(text, refresh=False)
        self._bar.update(done - self._bar.n)

    def _line(self, done: int, best, evals_per_second, run_best) -> None:
        """A log line after this generation, unless the last was under log_seconds ago (the first and last
        always)."""
        now = self._clock()
        last = done >= self.total
        if not last and self._logged is not None and now - self._logged < self._log_seconds:
            return
        self._logged = now
        elapsed, went = now - self._start, done - self._initial
        if last:
            when = f"took {duration(elapsed)}"
        else:
            when = f"ETA {duration(elapsed / went * (self.total - done)) if went > 0 else '?'}"
        print(
            f"cone-mj: gen {done}/{self.total} | {_status(best, evals_per_second, run_best)} | {when}",
            file=self._log,
            flush=True,
        )

    def close(self) -> None:
        self._bar.close()


def _status(best, evals_per_second, run_best) -> str:
    """'best 12.5 (run 14) | 33.0 eval/s': a generation's best fitness, the run's best so far, its rate."""
    text = f"best {best:.4g}" if best is not None else "best -"
    if run_best is not None:
        text += f" (run {run_best:.4g})"
    rate = evals_per_second
    return text + (f" | {rate:.1f} eval/s" if rate is not None and rate == rate else " | - eval/s")
