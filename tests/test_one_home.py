"""One home each (docs/architecture.md): the concepts issue 38 found defined twice stay defined once, module
names say which thing, the error lines have one shape-maker, and the formatter is never switched off."""

import ast
import subprocess
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "cone_mj"

# names that once had two or more homes: each is defined at the top level of exactly one module now
ONCE = (
    "heldout_seeds",  # core/seeds.py
    "TEST_LIFETIMES",
    "RESULT_KEYS",  # analysis/identity.py
    "job_key",
    "OVERRIDES",  # rundir/files.py
    "MULTIRUN",
    "migrate",  # resolve/config_schema.py
    "check_fits",  # core/memory.py
    "duration",  # core/progress.py
    "run_seed",  # core/checks.py
    "Job",  # experiment/job.py (the campaign's is CampaignJob)
)
NEVER = ("identity", "Pool")  # renamed to say which: identity_columns/job_key; PoolChoice
# module basenames that repeat on purpose: the same kind of thing in sibling packages, or a `python -m` face
SAME_KIND = {
    "registry.py": {"cone_mj/evo", "cone_mj/tasks"},  # each package's plug-in registry
    # `python -m cone_mj.play` is the face of experiment/play.py
    "play.py": {
        "cone_mj",
        "cone_mj/experiment",
    },
    # `python -m cone_mj.report` is the face of analysis/report.py
    "report.py": {
        "cone_mj",
        "cone_mj/analysis",
    },
}


def modules() -> list[Path]:
    return sorted(p for p in PKG.rglob("*.py") if "site" not in p.relative_to(PKG).parts[:2])


def top_level_names(path: Path) -> list[str]:
    names = []
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.append(node.name)
        elif isinstance(node, ast.Assign):
            names += [t.id for t in node.targets if isinstance(t, ast.Name)]
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.append(node.target.id)
    return names


def definitions() -> dict[str, list[str]]:
    where = defaultdict(list)
    for path in modules():
        for name in top_level_names(path):
            where[name].append(str(path.relative_to(ROOT)))
    return where


def test_each_concept_that_had_two_homes_has_one():
    where = definitions()
    assert {n: where[n] for n in ONCE if len(where[n]) != 1} == {}
    assert {n: where[n] for n in NEVER if where[n]} == {}


def test_the_definition_finder_sees_a_second_home(tmp_path):
    """The rule above can fail: a second top-level `heldout_seeds` is found."""
    (tmp_path / "a.py").write_text("def heldout_seeds():\n    pass\nX: int = 1\n")
    assert top_level_names(tmp_path / "a.py") == ["heldout_seeds", "X"]


def test_module_names_say_which_thing():
    """No two modules of the package share a basename unless SAME_KIND says why."""
    by_name = defaultdict(set)
    for path in modules():
        if path.name != "__init__.py":
            by_name[path.name].add(str(path.parent.relative_to(ROOT)))
    repeated = {n: dirs for n, dirs in by_name.items() if len(dirs) > 1}
    assert repeated == {n: d for n, d in SAME_KIND.items() if n in repeated}
    assert set(repeated) == set(SAME_KIND)  # an entry of SAME_KIND that no longer repeats goes too


def _strings_outside_docstrings(tree: ast.AST):
    docs = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docs.add(id(body[0].value))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            yield node


def test_error_and_warning_lines_are_shaped_in_core_messages():
    """`<prog>: error: ...` and `<prog>: warning: ...` are printed by core/messages alone (docstrings may show
    them)."""
    found = [
        f"{p.relative_to(ROOT)}:{s.lineno}"
        for p in modules()
        if p.relative_to(PKG).as_posix() != "core/messages.py"
        for s in _strings_outside_docstrings(ast.parse(p.read_text()))
        if ": error: " in s.value or ": warning: " in s.value or s.value.startswith(("error: ", "warning: "))
    ]
    assert found == []


def test_the_version_is_read_in_one_place():
    """cone_mj's version comes from the package metadata, in core/versions.py; nothing writes it down."""
    readers = [str(p.relative_to(ROOT)) for p in modules() if "metadata.version(" in p.read_text()]
    assert readers == ["cone_mj/core/versions.py"]
    assert [str(p.relative_to(ROOT)) for p in modules() if "__version__" in top_level_names(p)] == []


def test_the_formatter_is_never_switched_off():
    """`ruff format` formats every line: no skip or off markers (make lint checks the rest)."""
    marker = "fmt" + ":"
    files = subprocess.run(
        ["git", "-C", str(ROOT), "ls-files", "*.py"], capture_output=True, text=True, check=True
    ).stdout.split()
    hits = [
        f"{f}:{i}"
        for f in files
        if (ROOT / f).is_file()
        for i, line in enumerate((ROOT / f).read_text().splitlines(), 1)
        if f"# {marker} skip" in line or f"# {marker} off" in line
    ]
    assert hits == []
