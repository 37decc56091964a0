"""The registries are the one list of each concept's names: conf/, the schema, the CLI's errors and --help
agree.

Every check of a method is a property asked of each registered method (built-in or an entry point's), so a new
method needs no edit here (tests/evo/test_outside_method.py runs this file for a method from outside
cone_mj)."""

import dataclasses
import json

import numpy as np
import pytest
import yaml

from cone_mj.core.paths import conf_dir
from cone_mj.evo.params import EvoParams
from cone_mj.evo.registry import default_population_size, make_method, method_names, methods
from cone_mj.experiment.cli import compose, validate
from cone_mj.experiment.groups import GROUPS, group_options
from cone_mj.tasks.registry import TASKS, TEAM_TYPES
from tests.evo.helpers import ScriptedEvaluator, run_generation
from tests.state_roundtrip import save_load

from .helpers import cli

# the paper's order, listed first
BUILTIN = (
    "cne",
    "ccga",
    "mesp",
    "cone",
    "cone-1",
    "cone-2",
    "cone-3",
    "cone-4",
)
METHODS = list(methods())
OPTIONS = [(g, o) for g in GROUPS for o in group_options(g)]
PREDATORS = sorted({n for n, _ in TEAM_TYPES.values()})  # 2-6 predators (Table 1)


def _key(group: str) -> str:
    return "pool" if group == "eval" else "name"


@pytest.mark.parametrize("group", GROUPS)
def test_each_conf_file_is_a_registered_name_and_names_itself(group):
    files = {p.stem: yaml.safe_load(p.read_text()) for p in (conf_dir() / group).glob("*.yaml")}
    assert set(files) <= set(group_options(group))
    # a method from an entry point needs no file (its default is in Hydra's ConfigStore)
    if group == "method":
        assert set(BUILTIN) <= set(files)
    else:
        assert sorted(files) == sorted(group_options(group))
    for option, data in files.items():
        assert data[_key(group)] == option, (
            f"conf/{group}/{option}.yaml says {_key(group)}: {data[_key(group)]}"
        )


@pytest.mark.parametrize("group,option", OPTIONS, ids=[f"{g}={o}" for g, o in OPTIONS])
def test_every_registered_name_composes(group, option):
    assert compose([f"{group}={option}"])[group][_key(group)] == option


def test_the_built_in_methods_come_first_in_the_papers_order():
    assert method_names()[: len(BUILTIN)] == BUILTIN


@pytest.mark.parametrize("name", METHODS)
def test_a_method_name_is_written_once(name):
    entry = methods()[name]
    assert entry.cls.name == name or name in entry.cls.variants
    # the Params take the class's name
    assert entry.Params is EvoParams or entry.Params.method == entry.cls.name
    assert entry.summary and "\n" not in entry.summary


@pytest.mark.parametrize("name", METHODS)
def test_a_name_fixes_its_flags(name):
    entry = methods()[name]
    method = make_method(name, n_predators=2, population_size=48)
    assert all(getattr(method.params, k) == v for k, v in entry.fixed.items())
    assert type(method) is entry.cls and isinstance(method.params, entry.Params)
    for key, value in entry.fixed.items():  # a variant's flag cannot be switched back
        with pytest.raises(ValueError, match=f"{name} fixes {key}; do not override it"):
            make_method(name, n_predators=2, population_size=48, **{key: not value})


@pytest.mark.parametrize("name", METHODS)
@pytest.mark.parametrize("n", PREDATORS)
def test_each_params_class_owns_its_population_size_and_spends_the_budget(name, n):
    """The default population is the Params' own rule, and every method's generation costs CONE's evaluations
    (Sect. 3.8: one budget for every method), within 2 %."""
    entry = methods()[name]
    size = default_population_size(name, n)
    params = make_method(name, n_predators=n).params
    assert params.population_size == size == entry.Params(n_predators=n, **entry.fixed).population_for()
    budget = EvoParams(n_predators=n).budget()
    assert abs(params.evaluations_per_generation - budget) <= 0.02 * budget, (
        params.evaluations_per_generation,
        budget,
    )
    # the smoke protocol's scale keeps an elite
    entry.Params(n_predators=n, **entry.fixed).population_for(0.05)


@pytest.mark.parametrize("name", METHODS)
def test_params_round_trip_through_json(name):
    """A run's config and checkpoint hold the Params as JSON: they come back equal."""
    params = make_method(name, n_predators=3, population_size=48).params
    saved = json.loads(json.dumps(dataclasses.asdict(params)))
    assert type(params)(**saved) == params


@pytest.mark.parametrize("name", METHODS)
def test_a_method_runs_generations_in_one_batch_per_phase(name):
    evaluator = ScriptedEvaluator(3)
    method = make_method(name, seed=0, n_predators=3, population_size=48)
    for generation in range(2):
        before = len(evaluator.calls)
        record, phases = run_generation(method, evaluator)
        assert len(evaluator.calls) - before == len(phases) >= 1  # one evaluate() call per phase
        assert record["generation"] == generation
        assert (
            record["evaluations"] == sum(evaluator.calls[before:]) == method.params.evaluations_per_generation
        )
        assert record["total_evaluations"] == (generation + 1) * record["evaluations"]
        assert np.isfinite(record["best_fitness"])
        json.dumps(record)  # metrics.csv and the checkpoint take it as it is
    assert method.state.best_team.shape == (3, method.params.controller_genes)


def _run(method, generations=2):
    evaluator = ScriptedEvaluator(2, lambda teams, seeds, call: teams.sum(axis=2) + (seeds % 7)[:, None])
    return [run_generation(method, evaluator)[0] for _ in range(generations)]


def _results(records):
    return [{k: v for k, v in r.items() if k not in ("eval_seconds", "evals_per_second")} for r in records]


@pytest.mark.parametrize("name", METHODS)
def test_a_method_is_deterministic_and_resumes_exactly(name):
    kw = {"n_predators": 2, "population_size": 48}
    a, b, other = (make_method(name, seed=s, **kw) for s in (5, 5, 6))
    assert _results(_run(a)) == _results(_run(b))
    np.testing.assert_array_equal(a.state.genomes, b.state.genomes)
    assert _results(_run(other)) != _results(_run(make_method(name, seed=5, **kw)))
    resumed = make_method(name, seed=0, **kw)  # another seed: everything comes from the state
    resumed.load_state_dict(save_load(a.state_dict()))
    assert _results(_run(resumed)) == _results(_run(a))
    np.testing.assert_array_equal(resumed.state.genomes, a.state.genomes)


@pytest.mark.parametrize("name", METHODS)
def test_a_method_is_planned_from_the_command_line(name):
    _, plan = validate([f"method={name}", "protocol=smoke", "workers=0"])
    assert plan.method == name and plan.config["method"]["name"] == name
    assert plan.make_method().params.population_size == plan.method_params["population_size"]


@pytest.mark.parametrize("group", GROUPS)
def test_a_bad_option_is_told_with_the_registry_names(capsys, tmp_path, monkeypatch, group):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, f"{group}=nope")
    assert code == 2
    assert (
        err
        == f"cone-mj: error: {group}=nope is not allowed: choose one of {', '.join(group_options(group))}\n"
    )


def test_help_lists_every_registered_name(capsys):
    code, out, _ = cli(capsys, "--help")
    assert code == 0
    for group in GROUPS:
        line = next(line for line in out.splitlines() if line.strip().startswith(f"{group}=NAME"))
        assert " | ".join(group_options(group)) in line, (group, line)
    for family in TASKS.values():  # every task family's selector, with its values and default
        line = next(line for line in out.splitlines() if line.strip().startswith(f"task.{family.selector}=N"))
        assert (
            f"task={family.name}: " in line
            and family.range_text in line
            and f"(default {family.default})" in line
        )


def test_version_prints_cone_mj_and_what_results_depend_on(capsys):
    import cone_mj

    code, out, _ = cli(capsys, "--version")
    assert (
        code == 0
        and out.startswith(f"cone-mj {cone_mj.__version__} (mujoco ")
        and "numpy" in out
        and "python" in out
    )
