"""The layers of docs/architecture.md hold: each package imports only the packages below it and no two modules
import each other through any chain (imports inside functions included), no module is over MAX_LINES lines,
evo/ is free of MuJoCo, and nothing imports Hydra's private API."""

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "cone_mj"
# package -> the cone_mj packages it may import (besides itself); the picture is in docs/architecture.md
LAYERS = {
    "core": set(),
    "evo": {"core"},
    "world": {"core"},
    "control": {"core", "world"},
    "tasks": {"core", "world"},
    "evaluate": {"core", "world", "control", "tasks"},
    "env": {"core", "world", "control", "tasks"},
    "rundir": {"core"},
    "resolve": {"core", "world", "control", "tasks", "evaluate", "evo"},
    "analysis": {"core", "world", "control", "tasks", "evaluate", "evo", "rundir", "resolve"},
    "experiment": {
        "core",
        "world",
        "control",
        "tasks",
        "evaluate",
        "env",
        "evo",
        "rundir",
        "resolve",
        "analysis",
    },
}
# the campaign tools, above the runner and the read side
LAYERS["campaign"] = {"experiment", *LAYERS["experiment"]}
MAX_LINES = 300  # a module longer than this holds more than one concept: split it by concept


def imports_of(path: Path) -> set[str]:
    """Every module a file imports, at any depth of the file."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
    return names


def package_files(package: str) -> list[Path]:
    return sorted((PKG / package).rglob("*.py"))


def module_name(path: Path) -> str:
    parts = path.relative_to(PKG.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def module_graph() -> dict[str, set[str]]:
    """cone_mj module -> the cone_mj modules it imports (at any depth; `from a import b` names module a.b when
    that is a module, else a; a relative import is resolved against the importing module)."""
    modules = {module_name(p): p for p in PKG.rglob("*.py")}
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        edges = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
            else:
                continue
            for t in targets:
                while t and t not in modules:  # `import a.b.c` of a name inside a module
                    t = t.rpartition(".")[0]
                if t and t != name:
                    edges.add(t)
        graph[name] = edges
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_layers_are_a_strict_order():
    """No package may import one that may import it back, and what a layer below may import, this one may
    too."""
    for package, allowed in LAYERS.items():
        assert package not in allowed
        for below in allowed:
            assert package not in LAYERS[below], f"{package} and {below} may import each other"
            assert LAYERS[below] <= allowed, f"{package} may import {below} but not all that {below} imports"


def test_every_package_has_a_layer():
    packages = {p.name for p in PKG.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert packages == set(LAYERS)


@pytest.mark.parametrize("package", sorted(LAYERS))
def test_a_package_imports_only_the_layers_below_it(package):
    allowed = LAYERS[package] | {package}
    bad = []
    for path in package_files(package):
        for name in imports_of(path):
            parts = name.split(".")
            if (
                parts[0] == "cone_mj"
                and len(parts) > 1
                and (PKG / parts[1]).is_dir()
                and parts[1] not in allowed
            ):
                bad.append(f"{path.relative_to(PKG.parent)} imports {name}")
    assert bad == []


def test_no_module_imports_itself_through_others():
    """No circle of imports between modules of cone_mj, imports inside functions included."""
    assert circles(module_graph()) == []


def test_the_circle_finder_sees_a_circle_through_a_function_level_import():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    graph = module_graph()
    assert "cone_mj.rundir.files" in graph["cone_mj.rundir.config_file"]  # a module-level import
    assert "cone_mj.analysis.teams" in graph["cone_mj.analysis.video"]  # one inside a function


def test_no_module_is_over_the_line_limit():
    long = {
        str(p.relative_to(PKG.parent)): n
        for p in PKG.rglob("*.py")
        if (n := len(p.read_text().splitlines())) > MAX_LINES
    }
    assert long == {}


def test_evo_never_imports_mujoco_or_dm_control():
    bad = [
        f"{p.name}: {n}"
        for p in package_files("evo")
        for n in imports_of(p)
        if n.split(".")[0] in ("mujoco", "dm_control", "dm_env")
    ]
    assert bad == []
    code = (
        "import sys, cone_mj.evo, cone_mj.evo.registry as r; r.methods(); "
        "print(sorted(m for m in ('mujoco', 'dm_control') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


# subprocess's and os's ways to start a program
_RUNNERS = set("run Popen call check_call check_output getoutput system popen execvp spawnvp".split())


def git_calls(path: Path) -> list[int]:
    """The lines of `path` that start git: a subprocess or os call of "git ..." or ["git", ...]."""
    lines = []
    for node in ast.walk(ast.parse(path.read_text())):
        if not isinstance(node, ast.Call):
            continue
        name = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
        command = [*node.args[:1], *(k.value for k in node.keywords if k.arg == "args")]
        for c in command:
            first = c.elts[0] if isinstance(c, ast.List | ast.Tuple) and c.elts else c
            text = first.value if isinstance(first, ast.Constant) and isinstance(first.value, str) else ""
            if name in _RUNNERS and text.split()[:1] == ["git"]:
                lines.append(node.lineno)
    return lines


def test_the_library_never_runs_git():
    """No module of cone_mj starts git: a person's script does (tools/campaign.py; docs/experiments.md)."""
    calls = [f"{p.relative_to(PKG.parent)}:{n}" for p in PKG.rglob("*.py") for n in git_calls(p)]
    assert calls == []
    assert git_calls(PKG.parent / "tools" / "campaign.py")  # the check sees git where it is run


def test_nothing_imports_hydras_private_api():
    bad = [str(p) for p in PKG.rglob("*.py") if any(n.startswith("hydra._internal") for n in imports_of(p))]
    assert bad == []
    internal = [f"{p}: {n}" for p in PKG.rglob("*.py") for n in imports_of(p) if "_internal" in n.split(".")]
    assert internal == []  # no package's _internal modules (Hydra's, or any other's)


_FRAME_ATTRS = {"tb_frame", "f_locals", "f_globals", "f_back", "_getframe"}
_FRAME_CALLS = {"currentframe", "stack", "trace", "getouterframes", "getinnerframes", "getframeinfo"}


def frame_reads(source: str) -> list[int]:
    """The lines of `source` that read stack frames: sys._getframe, inspect's frame calls, their fields."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Attribute):
            continue
        of_inspect = node.attr in _FRAME_CALLS and getattr(node.value, "id", "") == "inspect"
        if node.attr in _FRAME_ATTRS or of_inspect:
            lines.append(node.lineno)
    return sorted(lines)


def process_global_writes(source: str) -> list[int]:
    """The lines of `source` that rewrite sys.argv (assigned, sliced, patched or mutated) or swap
    HYDRA_FULL_ERROR (anything but one os.environ.setdefault of it)."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Assign | ast.AugAssign | ast.AnnAssign):
            for t in node.targets if isinstance(node, ast.Assign) else [node.target]:
                base = t.value if isinstance(t, ast.Subscript) else t
                if ast.unparse(base) == "sys.argv":
                    lines.append(node.lineno)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            call, args = ast.unparse(node.func), [ast.unparse(a) for a in node.args]
            if call.startswith("sys.argv.") or args[:2] == ["sys", "'argv'"]:
                lines.append(node.lineno)
            if "'HYDRA_FULL_ERROR'" in args and call != "os.environ.setdefault":
                lines.append(node.lineno)
        if isinstance(node, ast.Subscript) and ast.unparse(node.slice) == "'HYDRA_FULL_ERROR'":
            lines.append(node.lineno)
    return sorted(lines)


def test_the_cli_reads_no_frames_and_swaps_no_process_globals():
    """The CLI stands on Hydra's public API: no stack frame is read (a traceback's locals named the file Hydra
    failed to write), sys.argv is the process's own (Hydra reads it), HYDRA_FULL_ERROR is only defaulted."""
    sources = {p.relative_to(PKG.parent): p.read_text() for p in PKG.rglob("*.py")}
    assert [f"{p}:{n}" for p, text in sources.items() for n in frame_reads(text)] == []
    assert [f"{p}:{n}" for p, text in sources.items() for n in process_global_writes(text)] == []
    seen = (
        "import sys, os, inspect\nsys.argv = ['x']\nsys.argv[1:] = []\nos.environ['HYDRA_FULL_ERROR'] = '1'\n"
        "os.environ.pop('HYDRA_FULL_ERROR')\nf = sys._getframe()\ninspect.stack()\ntb.tb_frame.f_locals\n"
    )
    assert (frame_reads(seen), process_global_writes(seen)) == ([6, 7, 8, 8], [2, 3, 4, 5])  # the checks see


def test_error_messages_are_cut_to_one_line_in_one_home():
    """core/checks.py's one_line/error_line/last_line, not inline `str(e).splitlines()[0]` (an IndexError on
    an empty message) or a module's own copy."""
    pattern = re.compile(r"str\(\w+\)(\.strip\(\))?\.splitlines\(\)")
    copies = [
        f"{p.relative_to(PKG.parent)}:{i}"
        for p in PKG.rglob("*.py")
        if p.name != "checks.py"
        for i, line in enumerate(p.read_text().splitlines(), 1)
        if pattern.search(line)
    ]
    assert copies == []
    defs = [
        f"{p.relative_to(PKG.parent)}: {n.name}"
        for p in PKG.rglob("*.py")
        if p.name != "checks.py"
        for n in ast.walk(ast.parse(p.read_text()))
        if isinstance(n, ast.FunctionDef)
        and n.name.strip("_") in ("one_line", "first_line", "last_line", "error_line")
    ]
    assert defs == []


def test_one_line_of_an_empty_or_multiline_message():
    from cone_mj.core.checks import error_line, last_line, one_line

    assert (one_line(ValueError("")), last_line(ValueError("  \n")), error_line(KeyError())) == (
        "ValueError",
        "ValueError",
        "KeyError",
    )
    assert one_line(ValueError("\n  first\nsecond\n")) == "first"
    assert last_line(RuntimeError("Traceback\n  File x\nValueError: bad\n")) == "ValueError: bad"
    assert error_line(RuntimeError("boom\n  at x\nValueError: bad")) == "boom; ValueError: bad"


def file_name_literals(source: str, names: set[str]) -> list[int]:
    """Lines where a string literal (not a docstring, not a piece of an f-string) is one of `names`."""
    tree = ast.parse(source)
    skip = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and body:
            if isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                skip.add(id(body[0].value))
        if isinstance(node, ast.JoinedStr):
            skip.update(id(v) for v in node.values)
    return sorted(
        n.lineno
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and n.value in names and id(n) not in skip
    )


def test_run_directory_file_names_have_one_home():
    """rundir/files.py names the files of a run directory (and Hydra's in it); no other module spells one as a
    string literal (docstrings and comments may name them)."""
    from cone_mj.rundir import files

    values = [v for k, v in vars(files).items() if k.isupper() and isinstance(v, str) and k != "TMP_SUFFIX"]
    names = {*values, *(Path(v).name for v in values), *files.HYDRA_FILES}
    spelled = [
        f"{p.relative_to(PKG.parent)}:{n}"
        for p in PKG.rglob("*.py")
        if p != PKG / "rundir" / "files.py"
        for n in file_name_literals(p.read_text(), names)
    ]
    assert spelled == []
    seen = '"""summary.json"""\nx = "summary.json"\ny = f"{x}.lock"\nz = run / ".hydra"\n'
    assert file_name_literals(seen, names) == [2, 4]  # the check sees them
