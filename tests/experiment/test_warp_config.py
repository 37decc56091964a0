"""eval=warp's bad input is one line before any run directory is written; eval=local never imports Warp.

Cheap (no kernel is compiled): these run in the default suite; the physics
checks of eval=warp are tests/evaluate/test_warp.py (marker gpu).
"""

import subprocess
import sys
import textwrap

import pytest

from cone_mj.experiment.cli import UsageError, validate

from .helpers import cli, run_dirs

SMOKE = ["protocol=smoke", "render=false"]


def test_importing_cone_mj_and_running_eval_local_does_not_import_warp(tmp_path):
    script = textwrap.dedent("""
        import sys
        import numpy as np
        import cone_mj
        from cone_mj.experiment.cli import validate
        from cone_mj.experiment.run import make_pool
        _, plan = validate(["protocol=smoke", "workers=0", "protocol.iterations=5"])
        with make_pool(plan) as pool:
            teams = np.zeros((2, plan.task.n_predators, 144))
            pool.evaluate(teams, np.arange(2, dtype=np.uint64))
        loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("warp", "mujoco_warp"))
        print("LOADED", loaded)
    """)
    out = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0, out.stderr
    assert "LOADED []" in out.stdout, out.stdout


@pytest.mark.parametrize(
    "overrides,expect",
    [
        (["eval.device=cuda"], "eval.device='cuda' is not allowed with eval=local: it is for eval=warp"),
        (["eval.nworld=64"], "eval.nworld=64 is not allowed with eval=local: it is for eval=warp"),
        (["eval=warp", "eval.device=gpu"], "eval.device='gpu' is not allowed: choose cpu, cuda or cuda:N"),
        (["eval=warp", "eval.nworld=0"], "eval.nworld=0 is not allowed: it must be an integer >= 1 or null"),
        (["eval=warp", "workers=2"], "eval.workers=2 is not allowed: it must be an integer in 0-0 or null"),
        (
            ["eval=warp", "eval.address=auto"],
            "eval.address='auto' is not allowed with eval=warp: it is for eval=ray",
        ),
    ],
)
def test_bad_eval_warp_values_are_one_line(overrides, expect):
    with pytest.raises(UsageError) as e:
        validate([*SMOKE, *overrides])
    assert str(e.value).startswith(expect) and "\n" not in str(e.value)


def test_eval_warp_plans_on_the_cpu_device():
    pytest.importorskip("mujoco_warp")
    _, plan = validate([*SMOKE, "eval=warp"])
    assert (plan.pool, plan.device, plan.nworld) == ("warp", "cpu", None)


def test_cuda_without_a_gpu_is_one_line_and_writes_nothing(capsys, tmp_path, monkeypatch):
    wp = pytest.importorskip("warp")
    pytest.importorskip("mujoco_warp")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(wp, "get_cuda_device_count", lambda: 0)
    code, out, err = cli(capsys, *SMOKE, "eval=warp", "eval.device=cuda")
    assert code == 2 and not out
    assert err == (
        "cone-mj: error: eval.device='cuda' is not allowed: Warp sees no CUDA GPU on this machine "
        "(no driver or no device); use eval.device=cpu\n"
    )
    assert run_dirs(tmp_path) == []


def test_a_device_index_that_does_not_exist_is_one_line(monkeypatch):
    wp = pytest.importorskip("warp")
    pytest.importorskip("mujoco_warp")
    monkeypatch.setattr(wp, "get_cuda_device_count", lambda: 1)
    with pytest.raises(UsageError) as e:
        validate([*SMOKE, "eval=warp", "eval.device=cuda:3"])
    assert str(e.value) == "eval.device='cuda:3' is not allowed: this machine has 1 CUDA device (cuda:0)"


def test_nworld_beyond_the_device_memory_is_one_line(capsys, tmp_path, monkeypatch):
    pytest.importorskip("mujoco_warp")
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, *SMOKE, "eval=warp", "eval.nworld=1000000000")
    assert code == 2 and err.count("\n") == 1
    assert err.startswith(
        "cone-mj: error: eval.nworld=1000000000 is not allowed: 1000000000 worlds need about "
    )
    assert "GB on cpu, which has" in err and "at most about" in err
    assert run_dirs(tmp_path) == []


def test_eval_warp_without_mujoco_warp_is_one_line(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(sys.modules, "mujoco_warp", None)  # import mujoco_warp now raises ImportError
    code, _, err = cli(capsys, *SMOKE, "eval=warp")
    assert code == 2 and err.count("\n") == 1
    assert err.startswith("cone-mj: error: eval='warp' is not allowed: MuJoCo Warp is not installed (")
    assert err.endswith("pip install -e '.[gpu]'\n")
    assert run_dirs(tmp_path) == []
