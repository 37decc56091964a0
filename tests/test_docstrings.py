"""The public API's docstrings (each name in the `__all__` of a module a docs/api/ page lists as `::: public`)
are Google style: each opens with one sentence on one line; every parameter of a function, method or class
constructor has its `Args:` entry; a function that returns a value has `Returns:` (or `Yields:`); an
exception a function raises itself is in its `Raises:`. Read with griffe (the docs extra), nothing imported
but the names a module's `__getattr__` gives."""

import ast
import builtins
import importlib
import inspect
import logging
import re
import textwrap
from pathlib import Path

import pytest

griffe = pytest.importorskip("griffe", reason="the docs extra is not installed (make setup installs it)")

ROOT = Path(__file__).resolve().parents[1]
MARK = re.compile(r"^::: public (\S+)[ \t]*$", re.MULTILINE)
PUBLIC = sorted({m for page in (ROOT / "docs" / "api").glob("*.md") for m in MARK.findall(page.read_text())})
SKIPPED = {"self", "cls"}  # and *args, **kwargs
KIND = griffe.DocstringSectionKind


@pytest.fixture(scope="module")
def package():
    return griffe.load("cone_mj", search_paths=[str(ROOT)], docstring_parser="google", resolve_aliases=True)


def sections(obj, warnings: list[str]) -> dict:
    """The docstring's sections (kind -> their items); griffe's warnings are added to `warnings`."""

    class Collect(logging.Handler):
        def emit(self, record):
            warnings.append(f"{obj.path}: {record.getMessage()}")

    logger, handler = logging.getLogger("griffe"), Collect(logging.WARNING)
    logger.addHandler(handler)
    try:
        parsed = obj.docstring.parse("google") if obj.docstring else []
    finally:
        logger.removeHandler(handler)
    out: dict = {}
    for section in parsed:
        items = section.value if isinstance(section.value, list) else [section.value]
        out.setdefault(section.kind, []).extend(items)
    return out


def body(function) -> list[ast.stmt]:
    """The function's own statements (nested functions and classes left out)."""
    node = ast.parse(textwrap.dedent(function.source)).body[0]
    out, todo = [], list(node.body)
    while todo:
        stmt = todo.pop()
        if isinstance(stmt, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef | ast.Lambda):
            continue
        out.append(stmt)
        todo += [c for c in ast.iter_child_nodes(stmt) if isinstance(c, ast.stmt | ast.expr)]
    return out


def raised(function) -> set[str]:
    """The exception classes the function raises itself, as written: `raise E(...)`, `raise m.E(...)`."""
    names = set()
    for node in body(function):
        if isinstance(node, ast.Raise) and node.exc is not None:
            for call in ast.walk(node.exc):
                if isinstance(call, ast.Call) and ast.unparse(call.func).rpartition(".")[2][:1].isupper():
                    names.add(ast.unparse(call.func))
    return names


def unlisted(function, listed: set[str]) -> list[str]:
    """The exceptions the function raises that Raises: lists neither by name nor by a base class (a
    CheckError is a ValueError), each resolved in the function's module."""
    try:
        scope = {**vars(builtins), **vars(importlib.import_module(function.module.path))}
    except ImportError:
        scope = dict(vars(builtins))

    def resolve(name: str):
        try:
            return eval(name, scope)  # a dotted name of the module's scope
        except (NameError, AttributeError, SyntaxError):
            return None

    bases = [c for c in map(resolve, listed) if isinstance(c, type)]
    out = []
    for name in sorted(raised(function)):
        cls = resolve(name)
        short = name.rpartition(".")[2]
        if short not in {n.rpartition(".")[2] for n in listed} and not (
            isinstance(cls, type) and any(issubclass(cls, b) for b in bases)
        ):
            out.append(short)
    return out


def returns_value(function) -> bool:
    """Whether the function returns a value (a `return` with one that is not None) or yields."""
    return any(
        isinstance(n, ast.Yield | ast.YieldFrom)
        or isinstance(n, ast.Return)
        and n.value is not None
        and not (isinstance(n.value, ast.Constant) and n.value.value is None)
        for n in body(function)
    )


def named(items) -> set[str]:
    return {str(getattr(i, "name", "") or "").lstrip("*") for i in items}


def exception_names(items) -> set[str]:
    return {str(i.annotation) for i in items}


def first_line(obj) -> list[str]:
    """The docstring's opening: one sentence on one line, then a blank line or nothing."""
    if not obj.docstring or not obj.docstring.value.strip():
        return [f"{obj.path}: no docstring"]
    lines = obj.docstring.value.splitlines()
    problems = []
    if len(lines) > 1 and lines[1].strip():
        problems.append(f"{obj.path}: the first sentence runs over more than one line")
    elif not lines[0].rstrip().endswith("."):
        problems.append(f"{obj.path}: the first line is not one sentence ending with '.': {lines[0]!r}")
    elif re.search(r"[.!?] [A-Z]", lines[0]):
        problems.append(f"{obj.path}: the first line holds more than one sentence: {lines[0]!r}")
    return problems


def parameters(function) -> list[str]:
    return [
        p.name
        for p in function.parameters
        if p.name not in SKIPPED
        and p.kind not in (griffe.ParameterKind.var_positional, griffe.ParameterKind.var_keyword)
    ]


def check_function(function, warnings, documented: set[str] | None = None, own: bool = True) -> list[str]:
    """A function's (or constructor's) problems; `documented`: Args entries given elsewhere (its class's)."""
    found = sections(function, warnings)
    args = named(found.get(KIND.parameters, [])) | (documented or set())
    problems = [
        f"{function.path}: parameter {p!r} has no Args: entry" for p in parameters(function) if p not in args
    ]
    if own and returns_value(function) and not (found.get(KIND.returns) or found.get(KIND.yields)):
        problems.append(f"{function.path}: it returns a value but has no Returns: (or Yields:) section")
    if own:
        listed = exception_names(found.get(KIND.raises, []))
        problems += [
            f"{function.path}: it raises {e} but Raises: does not list it" for e in unlisted(function, listed)
        ]
    return problems


def class_args(cls, warnings) -> set[str]:
    """The Args entries of a class's docstring, its __init__'s and those of its bases in cone_mj."""
    out = set()
    for c in [cls, *cls.mro()]:
        for obj in (c, c.members.get("__init__")):
            if obj is not None and obj.docstring:
                out |= named(sections(obj, warnings).get(KIND.parameters, []))
    return out


def check_class(cls, warnings) -> list[str]:
    """A class's problems: its docstring, its constructor's parameters, its public methods and properties."""
    problems = first_line(cls)
    documented = class_args(cls, warnings)
    init = cls.all_members.get("__init__")
    if init is not None and init.is_function and init.source:
        problems += check_function(init, warnings, documented, own=False)
    else:  # a dataclass: its fields
        problems += [
            f"{cls.path}: parameter {p!r} has no Args: entry" for p in parameters(cls) if p not in documented
        ]
    listed = exception_names(
        [
            r
            for c in (cls, cls.members.get("__init__"))
            if c is not None
            for r in sections(c, []).get(KIND.raises, [])
        ]
    )
    for hook in ("__init__", "__post_init__"):
        if hook in cls.members and cls.members[hook].is_function and cls.members[hook].source:
            problems += [
                f"{cls.path}: {hook} raises {e} but the class's Raises: does not list it"
                for e in unlisted(cls.members[hook], listed)
            ]
    for name, member in cls.members.items():
        if name.startswith("_") or member.is_alias:
            continue
        if member.is_function:
            problems += first_line(member) + check_function(member, warnings)
        elif "property" in member.labels:
            problems += first_line(member)
            sections(member, warnings)
    return problems


def check(obj, warnings) -> list[str]:
    """The problems of one public object (a class, function or constant)."""
    if obj.is_class:
        return check_class(obj, warnings)
    if obj.is_function:
        return first_line(obj) + check_function(obj, warnings)
    return first_line(obj)


def public(package, module_name: str):
    """(griffe object, whether it is the module's __getattr__) of each name in the module's __all__: the
    object the name is at run time (a function imported over its submodule's name is the function); a
    value only __getattr__ gives is that __getattr__, whose docstring the reference shows for it."""
    module = package if module_name == "cone_mj" else package[module_name.removeprefix("cone_mj.")]
    assert module.exports, f"{module_name} has no __all__"
    for name in module.exports:
        member = module.members.get(name)
        value = getattr(importlib.import_module(module_name), name)
        if member is not None and not (member.is_module and not inspect.ismodule(value)):
            yield (member.final_target if member.is_alias else member), False
        elif inspect.isclass(value) or inspect.isfunction(value):
            yield package[f"{value.__module__}.{value.__qualname__}".removeprefix("cone_mj.")], False
        else:
            getter = module.members["__getattr__"]
            assert name in (getter.docstring.value if getter.docstring else ""), f"{module_name}.{name}"
            yield getter, True


def test_the_api_pages_list_the_public_modules():
    assert {"cone_mj", "cone_mj.evo", "cone_mj.env.gym", "cone_mj.analysis.results"} <= set(PUBLIC)


@pytest.mark.parametrize("module_name", PUBLIC)
def test_every_public_name_has_a_google_style_docstring(package, module_name):
    problems, warnings = [], []
    for obj, getter in public(package, module_name):
        problems += first_line(obj) if getter else check(obj, warnings)
    assert problems + warnings == [], "\n".join(problems + warnings)


BAD = '''
def evaluate(teams, seeds, *, workers=1, **options):
    """Score teams.

    Args:
        teams: the teams.
        seeds: their seeds.
    """
    if workers < 1:
        raise ValueError("workers")
    return teams


class Pool:
    """A pool of workers
    on two lines."""

    def __init__(self, size: int):
        self.size = size

    def close(self, wait: bool):
        """Stop it."""
'''


def test_the_checker_finds_a_missing_entry(tmp_path):
    (tmp_path / "bad.py").write_text(BAD)
    module = griffe.load("bad", search_paths=[str(tmp_path)], docstring_parser="google")
    warnings = []
    problems = check(module["evaluate"], warnings) + check(module["Pool"], warnings)
    assert problems == [
        "bad.evaluate: parameter 'workers' has no Args: entry",
        "bad.evaluate: it returns a value but has no Returns: (or Yields:) section",
        "bad.evaluate: it raises ValueError but Raises: does not list it",
        "bad.Pool: the first sentence runs over more than one line",
        "bad.Pool.__init__: parameter 'size' has no Args: entry",
        "bad.Pool.close: parameter 'wait' has no Args: entry",
    ]
