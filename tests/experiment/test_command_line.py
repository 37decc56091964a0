"""The command line as cone-mj reads it before Hydra (experiment/command.py): overrides are what Hydra's own
override parser reads as one, a flag between overrides is refused in one line with the command that works, and
the program reads its process's command line and environment without rewriting them (issue 38 item 3)."""

import os
import sys

from cone_mj.core import versions
from cone_mj.experiment.command import Command

from .helpers import cli


def test_overrides_are_the_words_hydras_parser_reads_as_overrides():
    words = (
        "--config-dir",
        "/my conf",
        "protocol=tiny",
        "~seed",
        "+method.params.bst=0.4",
        "seed=[1",
        "--cfg",
    )
    words += ("job",)
    command = Command(words)
    # and a bad one
    assert command.overrides == [
        "protocol=tiny",
        "~seed",
        "+method.params.bst=0.4",
        "seed=[1",
    ]
    assert command.config_dirs() == ["/my conf"] and Command(("--config-dir=/a",)).config_dirs() == ["/a"]
    assert command.flag(("--cfg", "-c")) == "--cfg" and command.flag(("-m", "--multirun")) is None
    assert command.value("seed") == "[1" and command.value("protocol") == "tiny"
    assert command.flag_between_overrides() is None  # flags before or after the overrides: Hydra takes them
    between = Command(("a=1", "--cfg", "job", "b=2"))
    assert between.flag_between_overrides() == "--cfg" and between.flags_first() == [
        "--cfg",
        "job",
        "a=1",
        "b=2",
    ]


def test_a_flag_between_overrides_is_one_line_naming_the_command_that_works(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "seed=1", "-m", "method=cne,cone")
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert err == (
        "cone-mj: error: -m is not allowed between overrides (Hydra reads them as one run of words): "
        "give the flags first, cone-mj -m seed=1 method=cne,cone\n"
    )
    assert not (tmp_path / "runs").exists()
    code, out, err = cli(capsys, "seed=3", "--cfg", "job")  # after the last override: Hydra's parser takes it
    assert code == 0 and "seed: 3" in out, err


def test_the_program_reads_its_command_line_and_keeps_the_users_hydra_full_error(
    tmp_path, monkeypatch, capsys
):
    """sys.argv is the process's own (never rewritten); HYDRA_FULL_ERROR is defaulted, a user's value wins:
    with 0, Hydra prints its own report of a bad option."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("HYDRA_FULL_ERROR", raising=False)
    code, out, _ = cli(capsys, "--version")
    assert code == 0 and out == f"cone-mj {versions.line()}\n"
    assert os.environ["HYDRA_FULL_ERROR"] == "1"
    argv = list(sys.argv)
    monkeypatch.setenv("HYDRA_FULL_ERROR", "0")
    code, _, err = cli(capsys, "method=nope")
    assert code == 1 and "cone-mj: error" not in err and "method/nope" in err, err
    assert sys.argv == argv
