"""The worker process of the local pool: build the evaluator once, evaluate chunks, beat while busy."""

from __future__ import annotations

import os
import threading
import time
import traceback

HEARTBEAT_SECONDS = 0.5  # a busy worker says it is alive this often
BEAT = ("beat",)


def _die_with_parent(parent_pid: int) -> None:
    """Linux: the kernel ends this worker when the run's process dies (even by SIGKILL), mid-chunk or not."""
    try:
        import ctypes
        import signal

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the worker still ends at its next message
        return
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(0)


class _Heartbeat:
    """A worker thread that sends BEAT every HEARTBEAT_SECONDS while the worker evaluates a chunk."""

    def __init__(self, conn):
        self.conn, self.lock, self.busy = conn, threading.Lock(), threading.Event()
        threading.Thread(target=self._run, daemon=True).start()

    def _run(self) -> None:
        while True:
            self.busy.wait()
            time.sleep(HEARTBEAT_SECONDS)
            with self.lock:
                if not self.busy.is_set():
                    continue
                try:
                    self.conn.send(BEAT)
                except (BrokenPipeError, EOFError, OSError):
                    return

    def send(self, msg) -> None:
        """Send a chunk's answer; no heartbeat follows it."""
        with self.lock:
            self.busy.clear()
            self.conn.send(msg)


def worker_loop(conn, factory, parent_pid: int | None = None) -> None:
    """Worker loop: build the evaluator once, then evaluate chunks until told to stop or the parent is
    gone."""
    if parent_pid is not None:
        _die_with_parent(parent_pid)
    heart = _Heartbeat(conn)
    try:
        try:
            evaluator = factory()
            conn.send(("ready", int(evaluator.n_predators), int(evaluator.n_epochs)))
        except (BrokenPipeError, EOFError):
            raise
        except BaseException:
            conn.send(("error", traceback.format_exc()))
            return
        while True:
            msg = conn.recv()
            if msg[0] == "stop":
                return
            _, job, teams, seeds = msg
            heart.busy.set()
            try:
                result = ("ok", job, evaluator.evaluate(teams, seeds))
            except BaseException:
                result = ("error", job, traceback.format_exc())
            heart.send(result)
    except (BrokenPipeError, EOFError, ConnectionResetError):
        return  # the pool's process is gone: nothing to report to
