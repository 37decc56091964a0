"""A face whose optional dependency is missing says in one line what to install (issue 20), not a raw
ModuleNotFoundError."""

import subprocess
import sys

import pytest

CASES = [  # (the missing module, what the user imports, the extra the line names)
    ("pettingzoo", "import cone_mj.env.pettingzoo", "pettingzoo"),
    ("gymnasium", "import cone_mj.env.gym", "gym"),
    ("gymnasium", "import cone_mj; cone_mj.make_vec('pursuit', num_envs=2)", "gym"),
    ("stable_baselines3", "import cone_mj.env.sb3", "rl"),
]


@pytest.mark.parametrize(("missing", "statement", "extra"), CASES)
def test_a_missing_optional_dependency_is_one_line_naming_the_install(missing, statement, extra):
    code = (
        f"import sys; sys.modules[{missing!r}] = None\n"  # `import missing` now fails as if not installed
        "from cone_mj.core.optional import MissingDependency\n"
        f"try:\n    {statement}\nexcept MissingDependency as e:\n    print(e)\nelse:\n    print('no error')"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    line = out.stdout.strip()
    assert "\n" not in line
    assert f"pip install -e '.[{extra}]'" in line and "not installed" in line, line


def test_an_unrelated_missing_module_is_not_reworded():
    from cone_mj.core.optional import needs

    with pytest.raises(ModuleNotFoundError, match="no_such_module_xyz"), needs("x"):
        import no_such_module_xyz  # noqa: F401
