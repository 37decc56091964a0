"""A user's --config-dir (issue 20): a malformed YAML, an unknown key or a wrong type in one of its files, and
a file that shadows a shipped option each give one line naming the file or key, and nothing is written."""

import pytest

from .helpers import cli

LAB = "defaults:\n  - lab\n  - _self_\nname: mine\n"
CASES = {
    "malformed": (
        "protocol/mine.yaml",
        "generations: [1, 2\n",
        "protocol=mine",
        "protocol/mine.yaml: not valid YAML: expected ',' or ']'",
    ),
    "unknown key": (
        "protocol/mine.yaml",
        LAB + "foo: 1\n",
        "protocol=mine",
        "unknown key protocol.foo: the keys of",
    ),
    "wrong type": (
        "protocol/mine.yaml",
        LAB + "generations: abc\n",
        "protocol=mine",
        "protocol.generations='abc' is not allowed: it must be an integer",
    ),
    "shadows": (
        "method/cone.yaml",
        "population_size: 10\n",
        "method=cone",
        "method/cone.yaml is not allowed: it has the name of the shipped option method=cone",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_config_dir_file_is_one_line_and_writes_nothing(case, tmp_path, monkeypatch, capsys):
    name, text, choice, wanted = CASES[case]
    path = tmp_path / "myconf" / name
    path.parent.mkdir(parents=True)
    path.write_text(text)
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(
        capsys, "--config-dir", str(tmp_path / "myconf"), choice, "workers=0", "render=false"
    )
    assert code == 2, err
    assert err.count("\n") == 1 and wanted in err, err
    assert not (tmp_path / "runs").exists()


def test_cfg_job_checks_the_values_before_printing(tmp_path, monkeypatch, capsys):
    """`--cfg job seed=-1` printed the config unchecked (issue 20); a good one still prints."""
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "--cfg", "job", "seed=-1")
    assert code == 2 and out == "" and err.count("\n") == 1 and "seed=-1 is not allowed" in err, err
    code, out, err = cli(capsys, "--cfg", "job", "seed=3")
    assert code == 0 and "seed: 3" in out, err
    mine = tmp_path / "myconf" / "protocol"
    mine.mkdir(parents=True)
    (mine / "tiny.yaml").write_text(
        "name: tiny\ngenerations: 1\nn_epochs: 1\niterations: 20\narena_side: 1.0\n"
    )
    code, out, err = cli(capsys, "--config-dir", str(tmp_path / "myconf"), "protocol=tiny", "--cfg", "job")
    assert code == 0 and "name: tiny" in out, err
    code, out, err = cli(capsys, "--config-dir", str(tmp_path / "nowhere"), "protocol=tiny", "--cfg", "job")
    assert code == 2 and "--config-dir" in err and "no such directory" in err, err
    assert not (tmp_path / "runs").exists()


def test_cfg_with_a_sweep_is_one_line(tmp_path, monkeypatch, capsys):
    """`cone-mj -m seed=0,1 --cfg job` was Hydra's ValueError traceback."""
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "-m", "seed=0,1", "--cfg", "job")
    assert code == 2 and err.count("\n") == 1 and "--cfg shows one job: do not combine it with -m" in err, err
