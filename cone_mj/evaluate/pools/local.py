"""A process pool that evaluates batches of teams with any evaluator factory.

Each worker is a spawned process that builds its evaluator once from a
picklable factory, with BLAS pinned to one thread (the variables are set
before the worker's numpy loads). A batch is cut into contiguous chunks handed
to idle workers; each evaluation carries its own seed, so results are the same
on any number of workers. A worker that dies or raises stops the batch with a
RuntimeError naming the teams it held, never a hang: a busy worker sends a
heartbeat every HEARTBEAT_SECONDS from a thread, and one silent for
silence_timeout seconds (stopped by SIGSTOP, frozen, swapped out) fails the
batch the same way. The worker count is capped at MAX_WORKERS_PER_CORE per
core. This module does not import MuJoCo; a factory that builds the MuJoCo
evaluator imports it in the worker.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
import time
from collections.abc import Callable
from contextlib import contextmanager
from multiprocessing.connection import wait

import numpy as np

from cone_mj.evaluate.pools.shared import (
    BLAS_VARS,
    Closing,
    batch_stats,
    check_worker_count,
    chunk_bounds,
    default_workers,
)
from cone_mj.evaluate.pools.worker import BEAT, HEARTBEAT_SECONDS, worker_loop
from cone_mj.evaluate.result import EvalResult, concatenate

MIN_SILENCE_TIMEOUT = 4 * HEARTBEAT_SECONDS  # below this, a late heartbeat would pass for silence
SILENCE_TIMEOUT = 60.0  # seconds a busy worker may stay silent before the batch fails (docs/contracts.md)


@contextmanager
def _single_threaded_env():
    """BLAS thread variables = 1 while workers start (spawned children inherit them)."""
    saved = {k: os.environ.get(k) for k in BLAS_VARS}
    os.environ.update({k: "1" for k in BLAS_VARS})
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


STDLIB_START_METHODS = ("spawn", "forkserver", "fork")
UNGUARDED_MAIN_EXIT = 87  # a worker's exit code when it found itself re-running the main script's pool
UNGUARDED_MAIN = (
    "a spawned evaluation worker re-ran the main script's top level, which starts the work again: put the "
    'script\'s work under `if __name__ == "__main__":` (spawned workers import the main script), or give '
    "workers=0"
)


def refuse_in_a_starting_worker() -> None:
    """In a spawned worker still importing the main script (an unguarded script that starts a pool, a Problem
    or a run), one line and a known exit code, not multiprocessing's page of bootstrapping advice or a lock
    error from the parent's own run directory; the parent's pool names the fix."""
    if getattr(mp.current_process(), "_inheriting", False):  # what multiprocessing's own check reads
        print(f"cone_mj: {UNGUARDED_MAIN}", file=sys.stderr)
        raise SystemExit(UNGUARDED_MAIN_EXIT)


@contextmanager
def _stdlib_start_method():
    """While workers start, the global start method is a stdlib one.

    A spawned child sets the parent's global start method; under joblib's loky
    launcher that is 'loky', which the child cannot find ("cannot find context
    for 'loky'"): the pool's own spawn context is not enough.
    """
    current = mp.get_start_method(allow_none=True)
    if current is None or current in STDLIB_START_METHODS:
        yield
        return
    mp.set_start_method("spawn", force=True)
    try:
        yield
    finally:
        mp.set_start_method(current, force=True)


class EvaluationPool(Closing):
    """Evaluator over worker processes: `evaluate(teams, seeds, context=...) -> EvalResult`.

    n_workers: processes (default one per core); 0 evaluates in this process.
    chunks_per_worker: a batch is cut into about n_workers x this many chunks.
    timeout: seconds a batch may take before the pool gives up (None: no limit).
    silence_timeout: seconds a busy worker may send nothing (no heartbeat, no result) before the batch fails.
    """

    accepts_context = True

    def __init__(
        self,
        factory: Callable[[], object],
        n_workers: int | None = None,
        *,
        chunks_per_worker: int = 2,
        start_method: str = "spawn",
        startup_timeout: float = 300.0,
        timeout: float | None = None,
        silence_timeout: float = SILENCE_TIMEOUT,
    ):
        self.n_workers = default_workers() if n_workers is None else int(n_workers)
        if self.n_workers < 0:
            raise ValueError(f"n_workers={n_workers!r} is not allowed: it must be >= 0 (0 = in this process)")
        check_worker_count(self.n_workers)
        if not silence_timeout >= MIN_SILENCE_TIMEOUT:
            raise ValueError(
                f"silence_timeout={silence_timeout!r} is not allowed: at least {MIN_SILENCE_TIMEOUT:g} s"
            )
        self.silence_timeout = float(silence_timeout)
        if chunks_per_worker < 1:
            raise ValueError(f"chunks_per_worker={chunks_per_worker!r} is not allowed: it must be >= 1")
        self.chunks_per_worker, self.timeout = int(chunks_per_worker), timeout
        self.last_stats: dict = {}
        self._workers: list[tuple[mp.Process, object]] = []
        self._closed = False
        if self.n_workers == 0:
            self._local = factory()
            self.n_predators, self.n_epochs = int(self._local.n_predators), int(self._local.n_epochs)
            return
        if start_method not in STDLIB_START_METHODS:
            raise ValueError(
                f"start_method={start_method!r} is not allowed: use one of {', '.join(STDLIB_START_METHODS)}"
            )
        refuse_in_a_starting_worker()
        ctx = mp.get_context(start_method)
        with _single_threaded_env(), _stdlib_start_method():
            for _ in range(self.n_workers):
                parent, child = ctx.Pipe()
                proc = ctx.Process(target=worker_loop, args=(child, factory, os.getpid()), daemon=True)
                proc.start()
                child.close()
                self._workers.append((proc, parent))
        shapes = {self._handshake(w, startup_timeout) for w in range(self.n_workers)}
        if len(shapes) != 1:
            self.close()
            raise RuntimeError(
                f"workers built evaluators of different shapes (n_predators, n_epochs): {shapes}"
            )
        self.n_predators, self.n_epochs = shapes.pop()

    def _handshake(self, w: int, timeout: float) -> tuple[int, int]:
        proc, conn = self._workers[w]
        ready = wait([conn, proc.sentinel], timeout)
        try:
            msg = conn.recv() if conn in ready else None
        except (EOFError, OSError):
            msg = None
        if msg is None or msg[0] != "ready":
            proc.join(timeout=1.0)
            if msg is not None:
                tb = msg[1].strip()
                detail = f"{tb.splitlines()[-1]}\n{tb}"
            elif ready and proc.exitcode == UNGUARDED_MAIN_EXIT:
                detail = UNGUARDED_MAIN
            elif ready:
                detail = (
                    f"it exited with code {proc.exitcode} before it was ready (its own error is on "
                    "stderr above)"
                )
            else:
                detail = f"no answer within {timeout} s"
            self.close()
            raise RuntimeError(f"evaluation worker {w} failed to build its evaluator: {detail}")
        return msg[1], msg[2]

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray, context: str | None = None) -> EvalResult:
        """Evaluate a batch; `context` (e.g. "generation 3 (genotypes)") names it in errors."""
        if self._closed:
            raise RuntimeError("the evaluation pool is closed")
        teams, seeds = np.asarray(teams), np.asarray(seeds, dtype=np.uint64)
        started = time.perf_counter()
        if self.n_workers == 0:
            result = self._local.evaluate(teams, seeds)
        else:
            result = self._evaluate_chunks(teams, seeds, context or "the batch")
        self.last_stats = batch_stats(len(teams), time.perf_counter() - started)
        return result

    def _evaluate_chunks(self, teams, seeds, context: str) -> EvalResult:
        bounds = chunk_bounds(len(teams), self.n_workers, self.chunks_per_worker)
        n_chunks = len(bounds) - 1
        todo = list(range(n_chunks))[::-1]
        busy: dict[int, int] = {}  # worker -> chunk
        heard: dict[int, float] = {}  # worker -> when it last sent something
        deadline = None if self.timeout is None else time.monotonic() + self.timeout
        results: dict[int, EvalResult] = {}
        while todo or busy:
            for w in range(self.n_workers):
                if todo and w not in busy:
                    c = todo.pop()
                    part = slice(bounds[c], bounds[c + 1])
                    self._send(w, c, teams[part], seeds[part], bounds, context)
                    busy[w], heard[w] = c, time.monotonic()
            waiting = {self._workers[w][1]: w for w in busy} | {self._workers[w][0].sentinel: w for w in busy}
            now = time.monotonic()
            quiet = min(busy, key=heard.get)
            left = heard[quiet] + self.silence_timeout - now
            if deadline is not None:
                left = min(left, deadline - now)
            ready_list = wait(list(waiting), max(left, 0.0))
            now = time.monotonic()
            if deadline is not None and now >= deadline:
                w = min(busy)
                self._fail(w, busy[w], bounds, context, f"timed out after {self.timeout} s")
            for ready in ready_list:
                w = waiting[ready]
                if w not in busy:
                    continue
                msg = self._receive(w, busy[w], bounds, context)
                heard[w] = now
                if msg is not BEAT:
                    results[busy[w]] = msg
                    del busy[w]
            for w in busy:  # unread messages mean the worker is alive (e.g. this process was stopped, not it)
                if now - heard[w] >= self.silence_timeout and not self._workers[w][1].poll():
                    self._fail(
                        w,
                        busy[w],
                        bounds,
                        context,
                        f"sent nothing for {self.silence_timeout:g} s (stopped or hung; see "
                        "docs/contracts.md)",
                    )
        if len(teams) == 0:
            return results[0]
        return concatenate([results[c] for c in range(n_chunks)])

    def _send(self, w, c, teams, seeds, bounds, context) -> None:
        try:
            self._workers[w][1].send(("eval", c, teams, seeds))
        except (BrokenPipeError, EOFError, OSError):
            self._fail(w, c, bounds, context, "died")

    def _receive(self, w, c, bounds, context) -> EvalResult:
        proc, conn = self._workers[w]
        try:
            if not conn.poll():
                raise EOFError
            msg = conn.recv()
        except (EOFError, OSError):
            proc.join(timeout=1.0)
            self._fail(w, c, bounds, context, f"died (exit code {proc.exitcode})")
        if msg == BEAT:
            return BEAT
        if msg[0] != "ok":
            last = msg[-1].strip().splitlines()[-1]
            self._fail(w, c, bounds, context, "raised", reason=last, detail=msg[-1])
        return msg[2]

    def _fail(self, w, c, bounds, context, what, reason: str = "", detail: str = ""):
        self.close(force=True)
        message = (
            f"evaluation worker {w} {what} while evaluating teams {bounds[c]}-{bounds[c + 1] - 1} of "
            f"{context}"
        )
        raise RuntimeError(message + (f": {reason}" if reason else "") + (f"\n{detail}" if detail else ""))

    def close(self, force: bool = False) -> None:
        """Stop the workers (idempotent); `force` terminates them without waiting (after a failure)."""
        if self._closed:
            return
        self._closed = True
        for proc, conn in self._workers:
            try:
                if force:
                    proc.kill()  # SIGKILL: also ends a stopped (SIGSTOP) worker
                else:
                    conn.send(("stop",))
            except (BrokenPipeError, EOFError, OSError):
                pass
        for proc, conn in self._workers:
            proc.join(timeout=2.0)
            if proc.is_alive():
                proc.terminate()
                proc.join(timeout=2.0)
            conn.close()
