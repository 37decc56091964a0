"""SIGINT and SIGTERM at every point of a run where it writes or evaluates (before and after each os.fsync,
os.replace and evaluation, inside the checkpoint's commit too), then the one command the run printed: the
finished run equals an uninterrupted one, every time (issue 36: a checkpoint is the old one or the new one,
never neither). Each case runs the CLI in this process, so the signal lands deterministically at its point."""

from __future__ import annotations

import json
import os
import shlex
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from cone_mj.evo import trainer
from cone_mj.rundir import checkpoint
from tests.experiment.helpers import SMOKE, best_team, cli, metrics_without_wall_time

ARGS = [*SMOKE, "protocol.generations=2", "protocol.iterations=1", "seed=4"]
CASES = 60  # spread over every point of a run (about 90), SIGINT and SIGTERM in turn
RESULT_KEYS = ("best_fitness", "best_generation", "test", "evaluations", "generations_done", "complete")


class Points:
    """Counts the calls of os.fsync, os.replace and the trainer's evaluations; sends `sig` to this process at
    call `at` (before it when `after` is false, else right after it), once."""

    def __init__(self, monkeypatch, at: int | None = None, after: bool = False, sig: int = signal.SIGINT):
        self.at, self.after, self.sig, self.calls, self.fired = at, after, sig, [], False
        if monkeypatch is None:  # a description of the point only
            return
        real = {"fsync": os.fsync, "replace": os.replace, "evaluate": trainer._evaluate}
        for name, fn in real.items():
            monkeypatch.setattr(
                trainer if name == "evaluate" else os,
                "_evaluate" if name == "evaluate" else name,
                self._wrap(name, fn),
            )

    def _wrap(self, name, fn):
        def wrapped(*args, **kwargs):
            n = len(self.calls)
            self.calls.append((name, _what(name, args)))
            if n == self.at and not self.after:
                self._fire()
            out = fn(*args, **kwargs)
            if n == self.at and self.after:
                self._fire()
            return out

        return wrapped

    def _fire(self):
        self.fired = True
        # the Python handler runs inside this call: KeyboardInterrupt / Terminated
        signal.raise_signal(self.sig)

    def disarm(self):
        self.at = None


def _what(name, args) -> str:
    if name == "fsync":
        try:
            return os.readlink(f"/proc/self/fd/{args[0]}")
        except OSError:
            return "?"
    return str(args[1]) if name == "replace" else ""


def _result(run_dir):
    summary = json.loads((run_dir / "summary.json").read_text())
    return metrics_without_wall_time(run_dir), best_team(run_dir), {k: summary[k] for k in RESULT_KEYS}


def _same(a, b):
    assert a[0] == b[0] and len(a[0]) > 0
    assert a[1].keys() == b[1].keys() and all(np.array_equal(a[1][k], b[1][k]) for k in a[1])
    assert a[2] == b[2]


def _reference(root, args):
    """An uninterrupted run of `args` in root/run (its output silenced), and the points of it the hooks
    see."""
    import contextlib
    import io

    from tests.experiment.helpers import run

    with pytest.MonkeyPatch.context() as mp, contextlib.redirect_stdout(io.StringIO()):
        points = Points(mp)
        assert run(*args, f"hydra.run.dir={root / 'run'}") == 0
    return _result(root / "run"), points.calls


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return _reference(tmp_path_factory.mktemp("reference"), ARGS)


def _continued(start: list[str], err: str, sig: int, run_dir) -> list[str]:
    """The command an interrupted run's last line names (or, when it wrote nothing, the one that started
    it)."""
    last = err.strip().splitlines()[-1]
    word = "terminated (SIGTERM)" if sig == signal.SIGTERM else "interrupted"
    if "continue with: " not in last:  # stopped before it wrote anything: nothing is left, start it again
        assert (
            last == f"cone-mj: {word} before the run wrote anything; nothing was kept (run the command again)"
        )
        assert not run_dir.exists()
        return start
    assert last.startswith(f"cone-mj: {word}; continue with: "), last
    printed = shlex.split(last.partition("continue with: ")[2])  # as a shell reads it
    assert printed[0] == "cone-mj"
    return printed[1:]


def _interrupt_then_continue(run_dir, first: tuple, capsys, monkeypatch, then=()) -> int:
    """Run ARGS into run_dir, interrupted at `first` ((call, after, signal)), then the command its last line
    names, interrupted at each of `then` (counted from that command's start) in turn, then once more to its
    end; the number of interrupts."""
    start = [*ARGS, f"hydra.run.dir={run_dir}"]
    command, fired, finished, todo = start, 0, False, [first, *then]
    while todo:
        at, after, sig = todo[0]
        with monkeypatch.context() as mp:
            points = Points(mp, at % 6 if finished else at, after, sig)  # a finished run's resume: 6 calls
            code, _, err = cli(capsys, *command)
        if not points.fired:  # it ended before the point: the point goes to the resume of the finished run
            assert code == 0 and not finished, err
            command, finished = [f"resume={run_dir}"], True
            continue
        todo.pop(0)
        fired += 1
        assert code == 128 + sig, err
        command = _continued(start, err, sig, run_dir)
    code, _, err = cli(capsys, *command)
    assert code == 0, err
    return fired


N_POINTS = 45  # the calls of a run of ARGS (checked against the reference run)
CHAINS, PER_CHAIN = 10, 6  # 60 interrupts


def _chain(c: int) -> tuple[tuple[int, bool, int], list[tuple[int, bool, int]]]:
    """Chain c: the fresh run interrupted at one of CHAINS points spread over all of its 2 x N_POINTS, then
    each printed command at another point, SIGINT and SIGTERM in turn."""
    p = round(c * (2 * N_POINTS - 1) / (CHAINS - 1))
    signals = (signal.SIGINT, signal.SIGTERM)
    then = [
        ((q := (11 * c + 17 * k) % 40) // 2, bool(q % 2), signals[(c + k + 1) % 2])
        for k in range(PER_CHAIN - 1)
    ]
    return (p // 2, bool(p % 2), signals[c % 2]), then


@pytest.mark.parametrize("c", range(CHAINS))
def test_interrupts_at_any_point_each_continued_by_its_command_end_equal_to_an_uninterrupted_run(
    reference, tmp_path, monkeypatch, capsys, c
):
    want, calls = reference
    assert len(calls) == N_POINTS, [name for name, _ in calls]
    monkeypatch.chdir(tmp_path)
    first, then = _chain(c)
    assert _interrupt_then_continue(tmp_path / "run", first, capsys, monkeypatch, then) == PER_CHAIN
    _same(_result(tmp_path / "run"), want)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_an_interrupt_in_the_commits_directory_fsync_keeps_the_new_checkpoint(
    reference, tmp_path, monkeypatch, capsys, sig
):
    """The window of issue 36 case 1: state.json is committed, its directory fsync is interrupted."""
    want, calls = reference
    commits = [
        i + 1 for i, (name, what) in enumerate(calls) if name == "replace" and what.endswith("/state.json")
    ]
    assert len(commits) == 2 and all(
        calls[i][0] == "fsync" and calls[i][1].endswith("/checkpoint") for i in commits
    )
    monkeypatch.chdir(tmp_path)
    for k, at in enumerate(commits):
        assert _interrupt_then_continue(tmp_path / f"run{k}", (at, False, sig), capsys, monkeypatch) == 1
        _same(_result(tmp_path / f"run{k}"), want)


def test_a_checkpoint_is_the_old_or_the_new_one_whatever_call_of_its_save_is_interrupted(
    tmp_path, monkeypatch
):
    old = {"genomes": np.arange(4.0), "generation": 1}
    new = {"genomes": np.arange(4.0) + 1, "generation": 2}
    n_calls = None
    for at in range(40):
        folder = tmp_path / f"c{at}"
        checkpoint.save(folder, old, {"generation": 1})
        with monkeypatch.context() as mp:
            points = Points(mp, at // 2, bool(at % 2))
            try:
                checkpoint.save(folder, new, {"generation": 2})
            except KeyboardInterrupt:
                pass
        if not points.fired:
            n_calls = at // 2
            break
        state, runner = checkpoint.load(folder)
        assert runner["generation"] in (1, 2)
        assert np.array_equal(state["genomes"], (old if runner["generation"] == 1 else new)["genomes"])
    assert n_calls and n_calls >= 6  # every call of a save was interrupted, before and after


@pytest.mark.parametrize("delay, sig", [(0.3, signal.SIGINT), (1.0, signal.SIGTERM)])
def test_a_signal_at_some_moment_of_a_real_process_then_its_command_equals_an_uninterrupted_run(
    tmp_path, delay, sig
):
    """The same through a real process and a shell: the signal comes from outside, `delay` s into the run."""
    args = [*ARGS, "protocol.generations=6"]
    want, _ = _reference(tmp_path / "reference", args)
    run_dir = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "cone_mj", *args, f"hydra.run.dir={run_dir}"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    while "running" not in (line := proc.stdout.readline()):
        assert line, proc.communicate()
    time.sleep(delay)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    if proc.returncode == -sig:  # it finished before the signal came, which met the process on its way out
        assert "run directory:" in out, (out, err)
    elif proc.returncode:  # else it finished before the signal came
        last = err.strip().splitlines()[-1]
        assert proc.returncode == 128 + sig and "continue with: " in last, err
        env = {**os.environ, "PATH": f"{os.path.dirname(sys.executable)}:{os.environ['PATH']}"}
        done = subprocess.run(
            ["bash", "-c", last.partition("continue with: ")[2]],
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert done.returncode == 0, done.stderr
    _same(_result(run_dir), want)
