"""The registries are the one list of each concept's names: conf/, the schema, the CLI's errors and --help agree."""

import pytest
import yaml

from cone_mj.core.paths import conf_dir
from cone_mj.evo.registry import default_population_size, make_method, method_names, methods
from cone_mj.experiment.groups import GROUPS, group_options

from .helpers import cli


@pytest.mark.parametrize("group", GROUPS)
def test_each_conf_option_is_a_registered_name_and_names_itself(group):
    files = {p.stem: yaml.safe_load(p.read_text()) for p in (conf_dir() / group).glob("*.yaml")}
    assert sorted(files) == sorted(group_options(group))
    for option, data in files.items():
        key = "pool" if group == "eval" else "name"
        assert data[key] == option, f"conf/{group}/{option}.yaml says {key}: {data[key]}"


def test_method_names_have_one_spelling_from_the_classes():
    assert method_names() == ("cne", "ccga", "mesp", "cone", "cone-1", "cone-2", "cone-3", "cone-4")
    for name, entry in methods().items():
        assert entry.cls.name == name or name in entry.cls.variants
        method = make_method(name, n_predators=2, population_size=48)
        assert all(getattr(method.params, k) == v for k, v in entry.fixed.items())


def test_each_params_class_owns_its_population_size():
    # Table 3: CCGA/CONE 600 // n (whole sub-populations); MESP and CNE spend CONE's budget (Sect. 3.8)
    for name in method_names():
        size = default_population_size(name, 3)
        assert size == {"cne": 602}.get(name, 198), name
        assert make_method(name, n_predators=3).params.population_size == size


@pytest.mark.parametrize("group", GROUPS)
def test_a_bad_option_is_told_with_the_registry_names(capsys, tmp_path, monkeypatch, group):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, f"{group}=nope")
    assert code == 2
    assert err == f"cone-mj: error: {group}=nope is not allowed: choose one of {', '.join(group_options(group))}\n"


def test_help_lists_every_registered_name(capsys):
    code, out, _ = cli(capsys, "--help")
    assert code == 0
    for group in GROUPS:
        for option in group_options(group):
            assert option in out, (group, option)


def test_version_prints_cone_mj_and_what_results_depend_on(capsys):
    import cone_mj

    code, out, _ = cli(capsys, "--version")
    assert code == 0 and out.startswith(f"cone-mj {cone_mj.__version__} (mujoco ") and "numpy" in out and "python" in out
