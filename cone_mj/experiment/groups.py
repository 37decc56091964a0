"""The config groups of conf/ and the registry each one mirrors: a conf/<group>/<option>.yaml per registered
name (tests/experiment/test_registries.py holds them together); the order is the one listings and errors use.
A method registered from another package needs no YAML: `config_stored` gives it a structured default in
Hydra's ConfigStore."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

GROUPS = ("method", "task", "protocol", "prey", "eval")  # the config groups of conf/ with a registry
# the scales of SPEC §7 (and §11's search), smallest first
PROTOCOLS = ("smoke", "quick", "lab", "search", "paper")


def group_options(group: str) -> tuple[str, ...]:
    """The registered options of a config group, in listing order (empty for a group without a registry)."""
    if group == "method":
        from cone_mj.evo.registry import method_names

        return method_names()
    if group == "task":
        from cone_mj.tasks.registry import TASK_NAMES

        return TASK_NAMES
    if group == "prey":
        from cone_mj.control.prey import PREY_POLICIES

        return tuple(PREY_POLICIES)
    if group == "eval":
        from cone_mj.experiment.pool_choice import POOLS

        return tuple(POOLS)
    if group == "logger":
        from cone_mj.experiment.loggers import LOGGERS

        return LOGGERS
    return {"protocol": PROTOCOLS}.get(group, ())


def selectors_text(indent: int = 2) -> str:
    """`--help`'s lines for the task registry's selectors, one per family (the cone_mj_selectors resolver)."""
    from cone_mj.tasks.registry import TASKS

    lines = []
    for f in TASKS.values():
        what = f"{f'task.{f.selector}=N':<23}task={f.name}: {f.selector.replace('_', ' ')} {f.range_text}"
        lines.append(what.ljust(84) + f" (default {f.default})")
    return ("\n" + " " * indent).join(lines)


def ordered(group: str, options) -> list[str]:
    """Options as listed: the registered ones in registry order, then the others (e.g. --config-dir's)
    sorted."""
    known = group_options(group)
    options = list(options)
    return [o for o in known if o in options] + sorted(o for o in options if o not in known)


def options_text(group: str) -> str:
    """The registered options as `--help` lists them: `cne | ccga | ...` (the cone_mj_options resolver)."""
    return " | ".join(group_options(group))


def _plugin_search_path() -> list[str]:
    """The paths the installed Hydra SearchPathPlugins add (an outside package's own conf/,
    docs/extending.md)."""
    from hydra.core.config_search_path import ConfigSearchPath, SearchPathElement
    from hydra.core.plugins import Plugins
    from hydra.plugins.search_path_plugin import SearchPathPlugin

    class Collect(ConfigSearchPath):
        def __init__(self):
            self.elements: list[SearchPathElement] = []

        def get_path(self):
            return self.elements

        def append(self, provider, path, anchor=None):
            self.elements.append(SearchPathElement(provider, path))

        def prepend(self, provider, path, anchor=None):
            self.elements.insert(0, SearchPathElement(provider, path))

    paths = Collect()
    for plugin in Plugins.instance().discover(SearchPathPlugin):
        try:
            plugin().manipulate_search_path(paths)
        except Exception:  # a broken plugin is Hydra's to report when it composes
            continue
    return [str(e.path) for e in paths.elements if e.path]


def _yaml_in(path: str, group: str, option: str) -> bool:
    scheme, sep, rest = path.partition("://")
    if not sep:
        scheme, rest = "file", path
    try:
        if scheme == "pkg":
            # a namespace package's joins one part
            found = resources.files(rest.replace("/", ".").rstrip("."))
            return found.joinpath(group).joinpath(f"{option}.yaml").is_file()
        return scheme == "file" and (Path(rest) / group / f"{option}.yaml").is_file()
    except (ImportError, OSError, TypeError):
        return False


def config_stored(group: str = "method") -> tuple[str, ...]:
    """The registered options with no YAML in conf/ or a SearchPathPlugin's path: Hydra's ConfigStore holds
    their default (a YAML of the same name next to one would make Hydra validate it against it, with a
    warning)."""
    from cone_mj.core.paths import conf_dir

    paths = [str(conf_dir())] + _plugin_search_path()
    return tuple(o for o in group_options(group) if not any(_yaml_in(p, group, o) for p in paths))
