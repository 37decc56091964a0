"""Hydra's own mechanisms work: a sweeper plugin (optuna), --config-dir groups, and a bad value still gives
one line and no run directory."""

import pytest

from cone_mj.evo.registry import method_names
from cone_mj.rundir import read_config

from .helpers import SMOKE, cli, cli_process, run_dirs


@pytest.fixture
def quiet_optuna():
    """Optuna's info lines ("A new study created") go to the stderr of the first test that imported it."""
    optuna = pytest.importorskip("optuna")
    level = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    yield
    optuna.logging.set_verbosity(level)


OPTUNA = [
    "-m",
    "hydra/sweeper=optuna",
    "hydra.sweeper.n_trials=2",
    "hydra.sweeper.direction=maximize",
    "protocol.generations=1",
]


def test_an_optuna_sweep_over_a_method_parameter_runs_every_trial(
    tmp_path, monkeypatch, capsys, quiet_optuna
):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *OPTUNA, *SMOKE, "+method.params.mutation_p=interval(0.01,0.2)")
    assert code == 0, err
    jobs = sorted(p for p in (tmp_path / "runs" / "multirun").glob("*/*") if (p / "summary.json").is_file())
    assert len(jobs) == 2
    rates = [read_config(p)["method"]["params"]["mutation_p"] for p in jobs]
    assert all(0.01 <= r <= 0.2 for r in rates) and rates[0] != rates[1]


def test_a_bad_value_in_an_optuna_sweep_gives_one_line_and_no_run_directory(
    tmp_path, monkeypatch, capsys, quiet_optuna
):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *OPTUNA, *SMOKE, "+method.params.mutation_p=interval(2.0,3.0)")
    assert code == 2
    assert err.count("\n") == 1 and "method.params.mutation_p=" in err and "is not allowed" in err, err
    assert not (tmp_path / "runs").exists()


def test_a_bad_value_in_an_optuna_sweep_on_joblib_workers_leaves_no_run_directory(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    proc = cli_process(
        tmp_path,
        *OPTUNA,
        *SMOKE,
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        "hydra.sweeper.sampler.seed=1",
        "+method.params.mutation_p=interval(2.0,3.0)",
    )
    _, err = proc.communicate(timeout=600)
    code, lines = proc.returncode, [line for line in err.splitlines() if line.startswith("cone-mj")]
    assert (
        code == 2
        and lines
        and all("method.params.mutation_p=" in line and "is not allowed" in line for line in lines)
        and "Traceback" not in err
    ), err
    assert not (tmp_path / "runs").exists()


def test_a_sweeper_that_fails_after_the_sweep_directory_is_reserved_is_one_line_and_leaves_nothing(
    tmp_path, monkeypatch, capsys, quiet_optuna
):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(
        capsys,
        *OPTUNA,
        *SMOKE,
        "hydra.sweeper.direction=sideways",
        "+method.params.mutation_p=interval(0.01,0.2)",
    )
    assert code == 2 and err.startswith("cone-mj: error: Hydra's sweeper or launcher failed: ValueError: ")
    assert err.count("\n") == 1 and "direction" in err, err
    assert not (tmp_path / "runs").exists()


def test_a_protocol_from_config_dir_is_a_group_option(tmp_path, monkeypatch, capsys):
    extra = tmp_path / "myconf" / "protocol"
    extra.mkdir(parents=True)
    (extra / "tiny.yaml").write_text(
        "name: tiny\ngenerations: 1\nn_epochs: 1\niterations: 20\narena_side: 1.0\npopulation_scale: 0.04\n"
    )
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "--config-dir", str(tmp_path / "myconf"), "protocol=tiny", "workers=0")
    assert code == 0, err
    [run] = run_dirs(tmp_path)
    assert run.name.endswith("_cone_team2_tiny_seed0") and (run / "summary.json").is_file()
    code, _, err = cli(capsys, "--config-dir", str(tmp_path / "myconf"), "protocol=huge")
    assert (
        code == 2
        and "protocol=huge is not allowed: choose one of smoke, quick, lab, search, paper, tiny" in err
    )


def test_a_presets_axes_are_planned_before_the_first_job(tmp_path, monkeypatch, capsys):
    """hydra.sweeper.params (an experiment preset) count as sweep axes: their jobs are planned up front."""
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(
        capsys, "-m", "+experiment=fig15", *SMOKE, "seed=0", "task.team_type=2", "method=cone,cone-9"
    )
    assert code == 2 and err == (
        f"cone-mj: error: method=cone-9 is not allowed: choose one of {', '.join(method_names())}\n"
    ), err
    code, out, err = cli(capsys, "-m", "+experiment=fig15", *SMOKE, "seed=0", "task.team_type=11")
    assert code == 2 and "task.team_type=11 is not allowed" in err and err.count("\n") == 1, err
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").rglob("*"))
