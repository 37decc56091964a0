"""A user's --config-dir (issue 20): a malformed YAML, an unknown key or a wrong type in one of its files, and
a file that shadows a shipped option each give one line naming the file or key, and nothing is written."""

import pytest

from .helpers import cli

LAB = "defaults:\n  - lab\n  - _self_\nname: mine\n"
CASES = {
    "malformed": ("protocol/mine.yaml", "generations: [1, 2\n", "protocol=mine",
                  "protocol/mine.yaml: not valid YAML: expected ',' or ']'"),
    "unknown key": ("protocol/mine.yaml", LAB + "foo: 1\n", "protocol=mine", "unknown key protocol.foo: the keys of"),
    "wrong type": ("protocol/mine.yaml", LAB + "generations: abc\n", "protocol=mine",
                   "protocol.generations='abc' is not allowed: it must be an integer"),
    "shadows": ("method/cone.yaml", "population_size: 10\n", "method=cone",
                "method/cone.yaml is not allowed: it has the name of the shipped option method=cone"),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_config_dir_file_is_one_line_and_writes_nothing(case, tmp_path, monkeypatch, capsys):
    name, text, choice, wanted = CASES[case]
    path = tmp_path / "myconf" / name
    path.parent.mkdir(parents=True)
    path.write_text(text)
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, "--config-dir", str(tmp_path / "myconf"), choice, "workers=0", "render=false")
    assert code == 2, err
    assert err.count("\n") == 1 and wanted in err, err
    assert not (tmp_path / "runs").exists()
