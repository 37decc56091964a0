"""One rule per kind of seed, in core/checks.py: a run's seed is an integer >= 0 and < 2**63 (it travels as
int64) at every entry that takes one (the runner's seed=, a Method, a campaign's seeds, make run's --seed),
each entry keeping its own words; the held-out test's seeds are defined once (core/seeds.py)."""

import ast
from pathlib import Path

import pytest

from cone_mj.core import checks

PKG = Path(__file__).resolve().parents[2] / "cone_mj"
BAD = (-1, 2**63, True, 1.5)


def test_the_run_seed_rule_and_the_evaluation_seed_rule():
    assert [checks.is_run_seed(v) for v in (0, 2**63 - 1, *BAD)] == [True, True, False, False, False, False]
    with pytest.raises(
        checks.CheckError,
        match=r"^seed=9223372036854775808 is not allowed: it must be an integer "
        r">= 0 and < 2\*\*63$",
    ):
        checks.run_seed("seed", 2**63)
    assert checks.seed("seed", 2**64 - 1) == 2**64 - 1  # an evaluation's seed is a uint64
    with pytest.raises(checks.CheckError, match="below 2\\*\\*64"):
        checks.seed("seed", 2**64)


@pytest.mark.parametrize("seed", BAD[:2])
def test_every_entry_refuses_the_same_run_seeds(seed, tmp_path, capsys):
    from cone_mj.campaign import first_run
    from cone_mj.campaign.spec_file import SpecError, read_spec
    from cone_mj.evo.registry import make_method
    from cone_mj.experiment.cli import UsageError, validate

    with pytest.raises(UsageError, match=f"seed={seed} is not allowed"):
        validate(["protocol=smoke", f"seed={seed}"])
    with pytest.raises(checks.CheckError, match=f"^seed={seed} is not allowed"):
        make_method("cne", seed=seed, n_predators=2)
    spec = tmp_path / "campaign.yaml"
    spec.write_text(f"experiments: {{e: {{overrides: [], methods: [cne], seeds: [{seed}]}}}}\n")
    with pytest.raises(SpecError, match=r"seeds=\[.*\] is not allowed: a list of integers >= 0"):
        read_spec(spec)
    assert first_run.main(["--seed", str(seed)]) == 2
    assert f"--seed {seed} is not allowed: a seed is >= 0" in capsys.readouterr().err
    make_method("cne", seed=2**63 - 1, n_predators=2)  # the largest run seed


def _defined(node) -> list[str]:
    """The names a statement defines: a function's, an assignment's targets."""
    if isinstance(node, ast.FunctionDef):
        return [node.name]
    if isinstance(node, ast.Assign):
        return [t.id for t in node.targets if isinstance(t, ast.Name)]
    return []


def test_the_held_out_seeds_are_defined_once():
    homes = [
        f"{p.relative_to(PKG)}: {name}"
        for p in sorted(PKG.rglob("*.py"))
        for n in ast.walk(ast.parse(p.read_text()))
        for name in _defined(n)
        if name in ("heldout_seeds", "TEST_LIFETIMES")
    ]
    assert homes == ["core/seeds.py: TEST_LIFETIMES", "core/seeds.py: heldout_seeds"]
