"""The method registry, the only list of method names: every `Method` subclass with a `name` in cone_mj.evo,
then those of the installed packages' `cone_mj.methods` entry points, each with its `variants` (CONE-1..4:
CONE with fixed parameters). A new method is its module (and an entry point, outside cone_mj);
docs/extending.md."""

from __future__ import annotations

import dataclasses
import importlib
import importlib.metadata
import inspect
import logging
import pkgutil
from functools import cache

from cone_mj.core import checks, plugins
from cone_mj.evo.method import Method
from cone_mj.evo.params import EvoParams
from cone_mj.evo.strategy import Strategy
from cone_mj.evo.strategy_method import StrategyMethod, as_method


@dataclasses.dataclass(frozen=True)
class MethodEntry:
    """A registered name: the Method class and the parameters the name fixes (an ablation's switches)."""

    name: str
    cls: type[Method]
    fixed: dict

    @property
    def Params(self) -> type[EvoParams]:  # noqa: N802 (mirrors Method.Params)
        return self.cls.Params

    @property
    def summary(self) -> str:
        """First line of the class docstring (and what the variant switches off)."""
        doc = (self.cls.__doc__ or self.name).strip().splitlines()[0]
        return (
            doc
            if not self.fixed
            else f"{self.cls.name} with {', '.join(f'{k}={v}' for k, v in self.fixed.items())}"
        )


def _subclasses(cls):
    for sub in cls.__subclasses__():
        yield sub
        yield from _subclasses(sub)


ENTRY_POINTS = "cone_mj.methods"  # the entry-point group of methods from other packages (docs/extending.md)
_log = logging.getLogger(__name__)


def _named(classes, where) -> list[type[Method]]:
    """The named Method and Strategy classes among `classes` defined where `where(cls)` holds, a Strategy as
    its Method face."""
    out = []
    for c in classes:
        if not (inspect.isclass(c) and issubclass(c, (Method, Strategy)) and c.name and where(c)):
            continue
        if issubclass(c, Strategy):
            out.append(as_method(c))
        elif issubclass(c, Method) and not issubclass(c, StrategyMethod):
            out.append(c)
    return out


def _builtin() -> list[type[Method]]:
    """The named Method (and Strategy) subclasses of cone_mj.evo (every module of the package is imported
    once to find them)."""
    package = importlib.import_module("cone_mj.evo")
    for info in pkgutil.iter_modules(package.__path__):
        importlib.import_module(f"cone_mj.evo.{info.name}")
    found = [*_subclasses(Method), *_subclasses(Strategy)]
    return _named(found, lambda c: c.__module__.startswith("cone_mj.evo."))


def _outside() -> list[tuple[str, list[type[Method]]]]:
    """(entry point, its named Method subclasses) for each `cone_mj.methods` entry point; a broken one is one
    logged line naming it and its distribution, and is skipped."""
    found = []
    for where, obj in plugins.entry_points(ENTRY_POINTS, _log):
        if inspect.ismodule(obj):
            classes = _named(vars(obj).values(), lambda c, m=obj.__name__: c.__module__ == m)
        else:
            classes = _named([obj], lambda c: True)
        if not classes:
            _log.warning(
                "%s is skipped: it names no Method or Strategy subclass with a name, nor a module defining "
                "one",
                where,
            )
            continue
        found.append((where, classes))
    return found


def _entries(cls: type[Method]) -> list[MethodEntry]:
    return [MethodEntry(name, cls, dict(fixed)) for name, fixed in ((cls.name, {}), *cls.variants.items())]


@cache
def methods() -> dict[str, MethodEntry]:
    """List the registered methods: the built-ins in the paper's order, then the entry points' methods.

    Entry points' methods come in (order, name) order; one whose name is not lower case or is taken is
    skipped with a logged warning.

    Returns:
        Registry name -> MethodEntry (its class, its fixed parameters), variants included.

    Raises:
        RuntimeError: a built-in name registered twice.
    """
    out: dict[str, MethodEntry] = {}
    for cls in sorted(_builtin(), key=lambda c: (c.order, c.name)):
        for entry in _entries(cls):
            if entry.name in out:
                raise RuntimeError(
                    f"method name {entry.name!r} is registered twice ({out[entry.name].cls} and {cls})"
                )
            out[entry.name] = entry
    outside = [(where, cls) for where, classes in _outside() for cls in classes]
    for where, cls in sorted(outside, key=lambda wc: (wc[1].order, wc[1].name)):
        entries = _entries(cls)
        upper = [e.name for e in entries if e.name != e.name.lower()]
        if upper:  # get() and the command line look names up in lower case
            _log.warning("%s is skipped: method name %r is not lower case", where, upper[0])
            continue
        clash = [e.name for e in entries if e.name in out and out[e.name].cls is not cls]
        if clash:
            owner = out[clash[0]].cls
            _log.warning(
                "%s is skipped: method name %r is taken by %s.%s",
                where,
                clash[0],
                owner.__module__,
                owner.__qualname__,
            )
            continue
        out.update((e.name, e) for e in entries)
    return out


def method_names() -> tuple[str, ...]:
    """List every registered method name (cne, ccga, mesp, cone, cone-1..4, the entry points').

    Returns:
        The names, in the registry's order.
    """
    return tuple(methods())


def get(name: str) -> MethodEntry:
    """The entry of a registered name; one line naming the allowed names otherwise."""
    key = str(name).lower()
    if key not in methods():
        allowed = ", ".join(methods())
        raise checks.CheckError(
            "method", name, f"choose one of {allowed}", f"unknown method {name!r}; allowed: {allowed}"
        )
    return methods()[key]


def _with_fixed(entry: MethodEntry, params: dict) -> dict:
    """The given parameters and those the name fixes; ValueError when a given one contradicts a fixed one."""
    clash = {k for k in entry.fixed if k in params and params[k] != entry.fixed[k]}
    if clash:
        raise ValueError(f"{entry.name} fixes {', '.join(sorted(clash))}; do not override it")
    return {**params, **entry.fixed}


def make_method(name: str, seed: int = 0, **params) -> Method:
    """Build a method by registered name: cne, ccga, mesp, cone, an ablation cone-1..cone-4, an entry point's.

    Args:
        name: the registry name (any case).
        seed: the method's seed.
        **params (Any): its Params' keywords (n_predators=..., population_size=...).

    Returns:
        The Method (or the Strategy run as one).

    Raises:
        ValueError: an unknown name (one line naming the allowed ones), a parameter the name fixes, or a
            bad parameter.
    """
    entry = get(name)
    return entry.cls(seed=seed, **_with_fixed(entry, params))


def make_params(name: str, **params) -> EvoParams:
    """A registered method's Params, checked and sized, without building the Method (no arrays): what the
    runner validates a config with and then hands the Method it runs (`population_size=BudgetShare(scale)`
    for the method's share of the budget at a scale)."""
    entry = get(name)
    return entry.Params(**_with_fixed(entry, params))


def default_population_size(name: str, n_predators: int, **params) -> int:
    """The genotypes per population of a registered method for n predators: its Params' share of the budget.

    Args:
        name: the registry name.
        n_predators: the team's size.
        **params (Any): further Params keywords (hidden_units, trials, ...).

    Returns:
        The population size.

    Raises:
        ValueError: an unknown name or a bad parameter (one line).
    """
    entry = get(name)
    return entry.Params(n_predators=n_predators, **{**params, **entry.fixed}).population_size
