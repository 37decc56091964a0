"""The `gpu` marker: eval=warp's physics tests (MuJoCo Warp compiles its kernels on first use: minutes on a
cold cache) run only with CONE_MJ_WARP_TESTS=1, e.g. `CONE_MJ_WARP_TESTS=1 pytest -m gpu` (make test-gpu). And
SIGINT as a terminal gives it, whoever started the tests. And a source commit that holds still in a test."""

import os
import signal
from pathlib import Path

import pytest

from cone_mj.core import commit

WARP_TESTS = "CONE_MJ_WARP_TESTS"


def pytest_configure(config):
    # a shell without job control (nohup, `cmd &`, some CI runners) starts its background commands with SIGINT
    # ignored, and the processes they start inherit that: the interrupt tests would send SIGINT to runs that
    # cannot hear it. A Python handler is reset to the default at exec, so every run a test starts hears
    # SIGINT again.
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    config.addinivalue_line(
        "markers", f"gpu: eval=warp physics tests on MuJoCo Warp (minutes); run with {WARP_TESTS}=1"
    )


def pytest_collection_modifyitems(config, items):
    if os.environ.get(WARP_TESTS) == "1":
        return
    skip = pytest.mark.skip(reason=f"eval=warp physics test: set {WARP_TESTS}=1 (make test-gpu)")
    for item in items:
        if "gpu" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(autouse=True)
def _a_commit_that_holds_still_within_a_test(monkeypatch):
    """Within one test, the source commit a run records is read once per checkout: a campaign queue committing
    to this checkout while the tests run would otherwise read as a version change between a run the test
    made and its resume (a warning line the test did not expect). Each test reads it afresh."""
    read: dict[Path, str | None] = {}
    real = commit.source_commit

    def held(start):
        where = Path(start).resolve()
        if where not in read:
            read[where] = real(start)
        return read[where]

    monkeypatch.setattr(commit, "source_commit", held)
