"""A sweep interrupted in any job, or between two, continues with the one command its last line names
(`cone-mj resume=<sweep dir>`): complete jobs are skipped, the partial one resumed, the rest run, and every
job ends equal to an uninterrupted sweep's (issue 36 case 3). Running the same sweep into its directory again
is the same; another sweep there is refused in one line. A continued sweep runs in a child process (Hydra
reads one command line per process), so its output is captured at the file descriptors (capfd)."""

from __future__ import annotations

import shlex
import signal

import pytest

from cone_mj.experiment import callbacks
from tests.experiment.helpers import SMOKE, cli
from tests.rundir.test_interrupts import N_POINTS, Points, _result, _same

SWEEP = ["-m", *SMOKE, "protocol.generations=2", "protocol.iterations=1", "seed=0,1,2"]
JOBS = ["0_cone_team2_seed0", "1_cone_team2_seed1", "2_cone_team2_seed2"]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    import contextlib
    import io

    from tests.experiment.helpers import run

    root = tmp_path_factory.mktemp("sweep")
    with contextlib.redirect_stdout(io.StringIO()):
        assert run(*SWEEP, f"hydra.sweep.dir={root / 'sweep'}") == 0
    return {job: _result(root / "sweep" / job) for job in JOBS}


def _between_jobs(monkeypatch, job: int, sig: int):
    """Send `sig` as Hydra starts job `job` (in its launcher, outside any job's run)."""
    real, seen = callbacks.ValidateJobs.on_job_start, []

    def on_job_start(self, config, **kwargs):
        seen.append(1)
        if len(seen) == job + 1:
            signal.raise_signal(sig)
        return real(self, config, **kwargs)

    monkeypatch.setattr(callbacks.ValidateJobs, "on_job_start", on_job_start)


# (where, signal): inside job 0's first generation, in job 1's checkpoint commit, at job 2's end, as job 1
# starts
CASES = [
    (20, signal.SIGINT),
    (N_POINTS + 14, signal.SIGTERM),
    (2 * N_POINTS + 42, signal.SIGINT),
    ("between", signal.SIGTERM),
]


@pytest.mark.parametrize("at, sig", CASES, ids=["job0", "job1-commit", "job2-end", "between-jobs"])
def test_an_interrupted_sweep_continues_with_the_command_it_prints(
    reference, tmp_path, monkeypatch, capfd, at, sig
):
    monkeypatch.chdir(tmp_path)
    sweep = tmp_path / "sweep"
    with monkeypatch.context() as mp:
        if at == "between":
            _between_jobs(mp, 1, sig)
        else:
            Points(mp, at, False, sig)
        code, _, err = cli(capfd, *SWEEP, f"hydra.sweep.dir={sweep}")
    assert code == 128 + sig, err
    last = err.strip().splitlines()[-1]
    word = "terminated (SIGTERM)" if sig == signal.SIGTERM else "interrupted"
    assert last == f"cone-mj: {word}; continue with: cone-mj resume={sweep}", err
    done = [j for j in JOBS if (sweep / j / "summary.json").is_file()]
    kept = {j: (sweep / j / "summary.json").read_bytes() for j in done}
    code, out, err = cli(capfd, *shlex.split(last.partition("continue with: ")[2])[1:])
    assert code == 0, err
    assert out.count("complete, skipped") == len(done)
    for job in JOBS:
        _same(_result(sweep / job), reference[job])
    for job, summary in kept.items():  # a complete job is skipped, not run again
        assert (sweep / job / "summary.json").read_bytes() == summary


def test_the_same_sweep_again_into_its_directory_continues_it_and_another_is_refused(
    reference, tmp_path, monkeypatch, capfd
):
    monkeypatch.chdir(tmp_path)
    sweep = tmp_path / "sweep"
    with monkeypatch.context() as mp:
        Points(mp, N_POINTS + 30, True, signal.SIGINT)
        assert cli(capfd, *SWEEP, f"hydra.sweep.dir={sweep}")[0] == 130
    code, out, err = cli(capfd, *SWEEP, "workers=0", f"hydra.sweep.dir={sweep}")  # the same sweep
    assert code == 0, err
    assert "continuing the sweep of 3 jobs" in out and out.count("complete, skipped") == 1
    for job in JOBS:
        _same(_result(sweep / job), reference[job])
    code, out, err = cli(capfd, f"resume={sweep}")  # a complete sweep: every job skipped
    assert code == 0 and out.count("complete, skipped") == 3, err
    before = {p: p.read_bytes() for p in sweep.rglob("*") if p.is_file()}
    code, _, err = cli(capfd, *SWEEP[:-1], "seed=0,1", f"hydra.sweep.dir={sweep}")  # another sweep
    assert code == 2 and err.count("\n") == 1 and "another sweep" in err, err
    code, _, err = cli(capfd, f"resume={sweep}", "seed=3")
    assert code == 2 and err.count("\n") == 1 and "seed=3 is not allowed with resume=" in err, err
    assert {p: p.read_bytes() for p in sweep.rglob("*") if p.is_file()} == before
