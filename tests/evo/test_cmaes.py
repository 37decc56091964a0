"""CMA-ES (method=cmaes): one genotype is the whole team, the population spends the equal budget, genes stay
in range, a seed gives one run whatever numpy's global generator does, a state resumes bit for bit (through
state_dict and through the CLI, killed mid-run), and without cma the method refuses in one line."""

from __future__ import annotations

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

from cone_mj.core.checks import CheckError
from cone_mj.evo.params import EvoParams
from cone_mj.evo.registry import make_method, method_names
from tests.evo.helpers import ScriptedEvaluator, run_generation
from tests.experiment.helpers import ROOT, SMOKE, cli, same_results
from tests.state_roundtrip import save_load

SMALL = {"n_predators": 2, "population_size": 24}
MISSING = "CMA-ES needs cma, which is not installed: pip install -e '.[es]' (or pip install cma)"
TARGET = 0.3


def _evaluator(n=2):
    """Per-predator fitness: closeness of its genes to TARGET, plus a seed-dependent offset."""
    return ScriptedEvaluator(
        n, lambda teams, seeds, call: -((teams - TARGET) ** 2).sum(axis=2) + (seeds % 3)[:, None]
    )


def _records(method, generations, evaluator=None):
    evaluator = evaluator or _evaluator(method.params.n_predators)
    out = []
    for _ in range(generations):
        record, _ = run_generation(method, evaluator)
        out.append({k: v for k, v in record.items() if k not in ("eval_seconds", "evals_per_second")})
    return out


def test_cmaes_is_registered_after_the_papers_methods():
    names = method_names()
    assert "cmaes" in names and names.index("cmaes") > names.index("cone-4")


def test_one_genotype_is_the_whole_team_and_the_population_spends_the_budget():
    m = make_method("cmaes", seed=0, n_predators=3)
    p = m.params
    assert p.team_genes == 3 * 144 == m.state.es_mean0.size
    assert p.population_size == p.evaluations_per_generation == EvoParams(n_predators=3).budget() == 602
    asked = []

    def fitness(teams, seeds, call):
        asked.append(teams)
        return teams.sum(axis=2)

    record, _ = run_generation(m, ScriptedEvaluator(3, fitness))
    assert asked[0].shape == (602, 3, 144) and record["evaluations"] == 602
    assert m.n_populations == 3  # one population per predator of the team in the records


def test_the_first_mean_is_uniform_in_the_init_range_from_the_seed():
    a, b, c = (make_method("cmaes", seed=s, **SMALL, init_low=-1.0) for s in (3, 3, 4))
    ma, mb, mc = (m.state.es_mean0 for m in (a, b, c))
    assert np.array_equal(ma, mb) and not np.array_equal(ma, mc)
    assert -1.0 <= ma.min() < -0.9 and 0.9 < ma.max() <= 1.0
    steps = a.state.genomes - a.state.es_mean0.reshape(2, 144)
    assert np.sqrt(np.mean(steps**2)) == pytest.approx(a.params.sigma0, rel=0.05)  # N(mean, sigma0^2)


def test_cmaes_climbs_and_records_its_step_size():
    m = make_method("cmaes", seed=0, **SMALL, sigma0=0.2)
    records = _records(m, 12)
    assert records[-1]["best_fitness"] > records[0]["best_fitness"] + 2.0
    assert all(r["cma_sigma"] > 0 for r in records) and len(records[0]["pop_S"]) == 2


def test_genes_stay_in_the_gene_range():
    m = make_method(
        "cmaes", seed=1, n_predators=1, population_size=16, gene_low=-1.0, gene_high=1.0, sigma0=1.0
    )
    outward = ScriptedEvaluator(1, lambda teams, seeds, call: np.abs(teams).sum(axis=2))
    for _ in range(4):
        run_generation(m, outward)
        assert -1.0 <= m.state.genomes.min() and m.state.genomes.max() <= 1.0
    assert np.abs(m.state.genomes).max() > 0.99  # pushed against the bounds, not beyond


class _WarningES:
    """Stands for cma's ES at its tell: warns as cma's diagonal update does, then as anything else might."""

    def __init__(self, other):
        self.other = other

    def tell(self, solutions, values):
        warnings.warn(
            "elements of z2[k] are larger than 55: [(k, idx, values)]=[(0, [207], [57.6])]", stacklevel=1
        )
        if self.other:
            warnings.warn("a warning cone_mj does not know", stacklevel=1)


def test_cmas_z2_diagnostic_is_silenced_and_other_warnings_are_not():
    m = make_method("cmaes", seed=0, **SMALL)
    m._es = _WarningES(other=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning that escapes the tell fails the test
        m._tell(np.zeros(SMALL["population_size"]))
    m._es = _WarningES(other=True)
    with pytest.warns(UserWarning, match="does not know") as caught:
        m._tell(np.zeros(SMALL["population_size"]))
    assert [str(w.message) for w in caught] == ["a warning cone_mj does not know"]


def test_a_seed_gives_one_run_whatever_numpys_global_generator_does():
    np.random.seed(1)
    a = _records(make_method("cmaes", seed=5, **SMALL), 5)
    before = np.random.get_state()[1].copy()
    np.random.seed(2)
    np.random.standard_normal(7)
    moved = np.random.get_state()[1].copy()
    b = _records(make_method("cmaes", seed=5, **SMALL), 5)
    assert a == b
    assert np.array_equal(np.random.get_state()[1], moved)  # cma never drew from nor seeded it
    assert not np.array_equal(before, moved)
    assert _records(make_method("cmaes", seed=6, **SMALL), 5) != a


def test_a_state_resumes_bit_for_bit_through_state_dict():
    a = make_method("cmaes", seed=2, **SMALL)
    _records(a, 3)
    resumed = make_method("cmaes", seed=0, **SMALL)  # another seed: everything comes from the state
    resumed.load_state_dict(save_load(a.state_dict()))
    np.testing.assert_array_equal(resumed.state.genomes, a.state.genomes)
    assert _records(resumed, 3) == _records(a, 3)
    np.testing.assert_array_equal(resumed.state.genomes, a.state.genomes)
    assert resumed.state.es_fitness.shape == (6, 24)


def test_a_state_that_does_not_replay_is_refused_in_one_line():
    a = make_method("cmaes", seed=2, **SMALL)
    _records(a, 2)
    state = save_load(a.state_dict())
    state["es_fitness"] = state["es_fitness"][::-1].copy()
    with pytest.raises(ValueError, match="does not replay to its saved population") as e:
        make_method("cmaes", seed=2, **SMALL).load_state_dict(state)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("key, value", [("credit", "focal"), ("mutation_p", 0.1), ("keep_elite", True)])
def test_parameters_without_meaning_for_cmaes_are_refused(key, value):
    with pytest.raises(CheckError, match=f"^{key} is not allowed for cmaes: ") as e:
        make_method("cmaes", **SMALL, **{key: value})
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("sigma0", [0.0, -1.0, 20.5, float("nan"), "1"])
def test_a_bad_sigma0_is_one_line(sigma0):
    with pytest.raises(ValueError, match=f"^sigma0={sigma0!r} is not allowed: it must be a number in ") as e:
        make_method("cmaes", **SMALL, sigma0=sigma0)
    assert "\n" not in str(e.value)


def test_without_cma_the_method_refuses_in_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "cma", None)  # `import cma` now fails as if it were not installed
    with pytest.raises(ValueError) as e:
        make_method("cmaes", **SMALL)
    assert str(e.value) == MISSING


def test_without_cma_the_cli_refuses_in_one_line_and_writes_nothing(monkeypatch, tmp_path, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(sys.modules, "cma", None)
    code, out, err = cli(capsys, "method=cmaes", *SMOKE)
    assert (code, err) == (2, f"cone-mj: error: method cmaes: {MISSING}\n")  # not a traceback
    assert list(tmp_path.iterdir()) == []


def test_the_registry_imports_the_module_without_cma():
    code = (
        "import sys; sys.modules['cma'] = None\n"
        "from cone_mj.evo.registry import methods\n"
        "print(methods()['cmaes'].cls.__name__)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert done.stdout.strip() == "CMAES", done.stderr[-2000:]


KILL_AT = """
import os, signal, sys
from cone_mj.evo import trainer
from cone_mj.experiment.cli import main
real, calls = trainer._evaluate, []
def killing(evaluator, request):  # SIGKILL at the third generation's teams: two generations checkpointed
    calls.append(request.phase)
    if request.phase != "validation" and request.generation == 2:
        os.kill(os.getpid(), signal.SIGKILL)
    return real(evaluator, request)
trainer._evaluate = killing
sys.argv = ["cone-mj", *sys.argv[1:]]
sys.exit(main())
"""


def test_a_cmaes_run_killed_mid_run_and_resumed_equals_an_uninterrupted_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    args = ["method=cmaes", *SMOKE, "protocol.iterations=10", "protocol.approach_weight=0.3", "seed=3"]
    assert cli(capsys, *args, f"hydra.run.dir={tmp_path / 'whole'}")[0] == 0
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    killed = subprocess.run(
        [sys.executable, "-c", KILL_AT, *args, f"hydra.run.dir={tmp_path / 'killed'}"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert killed.returncode == -9, killed.stderr[-2000:]
    assert (tmp_path / "killed" / "metrics.csv").read_text().count("\n") == 3  # header and two generations
    code, _, err = cli(capsys, f"resume={tmp_path / 'killed'}")
    assert code == 0, err
    same_results(tmp_path / "whole", tmp_path / "killed")
    best, mean = np.loadtxt(tmp_path / "whole" / "metrics.csv", delimiter=",", skiprows=1, usecols=(1, 2)).T
    assert (best > mean).all()  # the teams differ in fitness: the resumed ES ranked them as the whole run's
