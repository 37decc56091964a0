"""The mkdocs hook of the API reference (mkdocs.yml, `hooks:`): a line `::: public MODULE` in a page becomes
one mkdocstrings block per name of MODULE's `__all__`, so the reference lists exactly the public names.

A name the module defines or imports is rendered by mkdocstrings under its public path (`cone_mj.evo.CCGA`);
a name only the module's `__getattr__` gives (read when first asked for) is rendered from the object: a class
or function by its defining module's path, anything else as a heading with that `__getattr__`'s docstring.
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import inspect
import re
from pathlib import Path

from mkdocs.exceptions import PluginError

MARK = re.compile(r"^::: public (\S+)[ \t]*$", re.MULTILINE)
SCOPES = (ast.If, ast.Try, ast.With)  # module-level blocks whose bindings are module names


def bound(body: list[ast.stmt]) -> set[str]:
    """The names a module's top level defines, assigns or imports (read from the source, nothing imported)."""
    out: set[str] = set()
    for node in body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            out.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            out |= {t.id for t in targets if isinstance(t, ast.Name)}
        elif isinstance(node, ast.Import | ast.ImportFrom):
            out |= {(a.asname or a.name).partition(".")[0] for a in node.names}
        elif isinstance(node, SCOPES):
            blocks = [node.body, getattr(node, "orelse", []), getattr(node, "finalbody", [])]
            blocks += [h.body for h in getattr(node, "handlers", [])]
            out |= set().union(*(bound(b) for b in blocks))
    return out


def public_names(module_name: str) -> tuple[list[str], set[str]]:
    """MODULE's `__all__` (in its order) and the names its source binds, read from the source (a module slow
    to import costs nothing); a module without `__all__` declares no public API and is refused."""
    source = Path(importlib.util.find_spec(module_name).origin).read_text()
    body = ast.parse(source).body
    for node in body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "__all__" for t in node.targets):
            return list(ast.literal_eval(node.value)), bound(body)
    raise PluginError(f"::: public {module_name}: the module has no __all__ to list")


def _is_submodule(path: str) -> bool:
    """Whether `path` also names a module (cone_mj.evo.specialization: the function imported over it)."""
    try:
        return importlib.util.find_spec(path) is not None
    except ModuleNotFoundError:  # its parent is a module, not a package
        return False


def block(module_name: str, name: str, static: set[str]) -> str:
    """The markdown that documents MODULE.NAME; `static`: the names MODULE's source binds."""
    path = f"{module_name}.{name}"
    if name in static and not _is_submodule(path):  # a name bound over a submodule is the name's object
        return f"::: {path}"
    module = importlib.import_module(module_name)
    obj = getattr(module, name)  # the module's __getattr__ gives it
    if inspect.isclass(obj) or inspect.isfunction(obj):
        return f"::: {obj.__module__}.{obj.__qualname__}\n    options:\n      heading: {name}"
    about = inspect.getdoc(module.__getattr__) or ""
    return f"## `{name}` {{ #{path} .doc-heading }}\n\n`{type(obj).__name__}`, from `__getattr__`: {about}"


def expand(markdown: str) -> str:
    """Every `::: public MODULE` line of a page replaced by its blocks."""

    def blocks(match: re.Match) -> str:
        names, static = public_names(match[1])
        return "\n\n".join(block(match[1], name, static) for name in names)

    return MARK.sub(blocks, markdown)


def on_page_markdown(markdown: str, **_) -> str:
    """mkdocs' page event: the page's markdown before mkdocstrings renders it."""
    return expand(markdown)
