"""A smoke-scale sweep of every method, made once per session (about 3 s a run)."""

import os
from pathlib import Path

import pytest

from tests.experiment.helpers import run

METHODS = ("cne", "ccga", "mesp", "cone")
SMOKE = ["protocol=smoke", "workers=0", "protocol.generations=2", "protocol.iterations=20", "render=false"]


def sweep_in(where: Path, overrides: list[str]) -> Path:
    """Run `cone-mj -m overrides` in `where`; the sweep directory it wrote."""
    where.mkdir(parents=True, exist_ok=True)
    old = os.getcwd()
    os.chdir(where)
    try:
        assert run("-m", *overrides) == 0
    finally:
        os.chdir(old)
    (sweep,) = (where / "runs" / "multirun").iterdir()
    return sweep


@pytest.fixture(scope="session")
def sweep(tmp_path_factory) -> Path:
    return sweep_in(tmp_path_factory.mktemp("sweep"), [f"method={','.join(METHODS)}", *SMOKE])
