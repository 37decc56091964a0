"""The method registry, the only list of method names: every `Method` subclass with a `name` in cone_mj.evo,
plus its `variants` (CONE-1..4: CONE with fixed parameters). A new method is its module and its conf/ YAML."""

from __future__ import annotations

import dataclasses
import importlib
import pkgutil
from functools import cache

from cone_mj.core import checks
from cone_mj.evo.method import Method
from cone_mj.evo.params import EvoParams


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
        return doc if not self.fixed else f"{self.cls.name} with {', '.join(f'{k}={v}' for k, v in self.fixed.items())}"


def _subclasses(cls):
    for sub in cls.__subclasses__():
        yield sub
        yield from _subclasses(sub)


@cache
def methods() -> dict[str, MethodEntry]:
    """name -> MethodEntry, in the paper's order (every module of cone_mj.evo is imported once to find them)."""
    package = importlib.import_module("cone_mj.evo")
    for info in pkgutil.iter_modules(package.__path__):
        importlib.import_module(f"cone_mj.evo.{info.name}")
    found = sorted({c for c in _subclasses(Method) if c.name}, key=lambda c: (c.order, c.name))
    out: dict[str, MethodEntry] = {}
    for cls in found:
        for name, fixed in ((cls.name, {}), *cls.variants.items()):
            if name in out:
                raise RuntimeError(f"method name {name!r} is registered twice ({out[name].cls} and {cls})")
            out[name] = MethodEntry(name, cls, dict(fixed))
    return out


def method_names() -> tuple[str, ...]:
    return tuple(methods())


def get(name: str) -> MethodEntry:
    """The entry of a registered name; one line naming the allowed names otherwise."""
    key = str(name).lower()
    if key not in methods():
        allowed = ", ".join(methods())
        raise checks.CheckError("method", name, f"choose one of {allowed}", f"unknown method {name!r}; allowed: {allowed}")
    return methods()[key]


def make_method(name: str, seed: int = 0, **params) -> Method:
    """A method by name: cne, ccga, mesp, cone, or an ablation cone-1..cone-4 (SPEC §5)."""
    entry = get(name)
    clash = {k for k in entry.fixed if k in params and params[k] != entry.fixed[k]}
    if clash:
        raise ValueError(f"{entry.name} fixes {', '.join(sorted(clash))}; do not override it")
    return entry.cls(seed=seed, **{**params, **entry.fixed})


def default_population_size(name: str, n_predators: int, **params) -> int:
    """Genotypes per population of a registered method for n predators: its Params' share of the budget."""
    entry = get(name)
    return entry.Params(n_predators=n_predators, **{**params, **entry.fixed}).population_size
