"""Progress off a terminal (issue 36): no bar, but a plain line per generation in the run's log (at most one
every LOG_SECONDS, the first and last always) with the generation, best fitness and ETA; on a terminal the bar
only."""

import io
import subprocess
import sys

from cone_mj.core.progress import LOG_SECONDS, Progress, duration


class _Stream(io.StringIO):
    def __init__(self, tty: bool):
        super().__init__()
        self.tty = tty

    def isatty(self):
        return self.tty


class _Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def _run(bar_stream, log, clock, steps, seconds_each, total=10, enabled=None):
    progress = Progress(total, 0, stream=bar_stream, enabled=enabled, log=log, clock=clock)
    for done in range(1, steps + 1):
        clock.now += seconds_each
        progress.update(done, 12.5, 33.0, 14.0)
    progress.close()


def test_off_a_terminal_a_line_per_generation_with_best_and_eta():
    pipe, log, clock = _Stream(False), _Stream(False), _Clock()
    _run(pipe, log, clock, 10, LOG_SECONDS)
    lines = log.getvalue().splitlines()
    assert pipe.getvalue() == ""  # no bar, no carriage returns
    assert (
        lines[0] == f"cone-mj: gen 1/10 | best 12.5 (run 14) | 33.0 eval/s | ETA {duration(9 * LOG_SECONDS)}"
    )
    assert [line.split(" | ")[0] for line in lines] == [f"cone-mj: gen {n}/10" for n in range(1, 11)]
    assert lines[-1].endswith(f" | took {duration(10 * LOG_SECONDS)}")


def test_fast_generations_are_logged_at_most_every_log_seconds_first_and_last_always():
    log, clock = _Stream(False), _Clock()
    _run(_Stream(False), log, clock, 100, LOG_SECONDS / 4, total=100)
    gens = [int(line.split()[2].split("/")[0]) for line in log.getvalue().splitlines()]
    assert gens == [*range(1, 100, 4), 100]  # a generation every LOG_SECONDS / 4: every 4th, and the last


def test_on_a_terminal_the_bar_only_and_disabled_means_nothing():
    tty, log = _Stream(True), _Stream(False)
    _run(tty, log, _Clock(), 3, 1.0)
    assert "gen 3/10" in tty.getvalue() and log.getvalue() == ""
    quiet_bar, quiet_log = _Stream(False), _Stream(False)
    _run(quiet_bar, quiet_log, _Clock(), 3, 1.0, enabled=False)
    assert quiet_bar.getvalue() == quiet_log.getvalue() == ""


def test_a_run_into_a_pipe_logs_its_generations(tmp_path):
    """`cone-mj ... | cat` (or Slurm, nohup): the run's stdout holds a line for its first and last
    generation."""
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "cone_mj",
            "protocol=smoke",
            "workers=0",
            "render=false",
            "protocol.generations=2",
            "protocol.iterations=20",
            "hydra.run.dir=run",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stdout.splitlines() if line.startswith("cone-mj: gen ")]
    assert lines[0].startswith("cone-mj: gen 1/2 | best ") and " | ETA " in lines[0], done.stdout
    assert lines[-1].startswith("cone-mj: gen 2/2 | best ") and " | took " in lines[-1], done.stdout
    assert "\r" not in done.stdout + done.stderr
