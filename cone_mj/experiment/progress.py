"""A one-line progress bar on stderr (generation, best fitness, evaluations/s, ETA); silent off a terminal."""

from __future__ import annotations

import shutil
import sys
import time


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


class Progress:
    """`update(generations_done, best, evals_per_second, run_best)` after each generation; `close()` at the end."""

    def __init__(self, total: int, done: int = 0, stream=None, enabled: bool | None = None, width: int = 24):
        self.stream = sys.stderr if stream is None else stream
        if enabled is None:
            isatty = getattr(self.stream, "isatty", None)
            enabled = bool(isatty and isatty())
        self.enabled, self.total, self.start_done, self.width = enabled, total, done, width
        self.started = time.perf_counter()
        self._shown = False
        if self.enabled:
            self._draw(done, None, None)

    def _draw(self, done: int, best, rate, run_best=None) -> None:
        frac = done / self.total if self.total else 1.0
        filled = int(round(frac * self.width))
        bar = "#" * filled + "-" * (self.width - filled)
        spent = time.perf_counter() - self.started
        segment = done - self.start_done
        eta = spent / segment * (self.total - done) if segment > 0 else float("nan")
        parts = [f"gen {done}/{self.total} [{bar}]"]
        parts.append(f"best {best:.4g}" if best is not None else "best -")
        if run_best is not None:
            parts[-1] += f" (run {run_best:.4g})"
        parts.append(f"{rate:.1f} eval/s" if rate is not None and rate == rate else "- eval/s")
        parts.append(f"ETA {duration(eta)}" if done < self.total else f"took {duration(spent)}")
        line = " | ".join(parts)
        columns = shutil.get_terminal_size((100, 20)).columns
        self.stream.write("\r" + line[: max(columns - 1, 20)].ljust(min(columns - 1, 100)))
        self.stream.flush()
        self._shown = True

    def update(self, done: int, best: float | None, evals_per_second: float | None,
               run_best: float | None = None) -> None:
        """After generation `done - 1`: its best fitness, the run's best so far, evaluations/s."""
        if self.enabled:
            self._draw(done, best, evals_per_second, run_best)

    def close(self) -> None:
        if self.enabled and self._shown:
            self.stream.write("\n")
            self.stream.flush()
            self._shown = False
