"""A user's --config-dir (command.Command reads its directories): the compose API's search path for them, and
the shipped options it may not shadow (Hydra would silently take the shipped one: its config directory comes
first in the search path)."""

from __future__ import annotations

from pathlib import Path


def search_path(dirs: list[str]) -> list[str]:
    """The override that puts --config-dir's directories on the compose API's search path, as Hydra's does."""
    paths = [f"file://{Path(d).resolve()}" for d in dirs]
    return [f"hydra.searchpath=[{','.join(paths)}]"] if paths else []


def check(dirs: list[str]) -> None:
    """A user's --config-dir may add options, not shadow shipped ones (docs/architecture.md)."""
    from cone_mj.core.paths import conf_dir

    for given in dirs:
        if not Path(given).is_dir():
            raise ValueError(f"--config-dir {given} is not allowed: no such directory")
        clashes = shadowed_options(given, str(conf_dir()))
        if clashes:
            raise ValueError(clashes[0] + (f" ({len(clashes) - 1} more)" if len(clashes) > 1 else ""))


def shadowed_options(config_dir: str, shipped: str) -> list[str]:
    """The YAML files under a user's --config-dir named as a shipped option of the same group (Hydra would
    silently take the shipped one: the shipped config directory comes first in its search path)."""
    user, ours = Path(config_dir), Path(shipped)
    if not user.is_dir():
        return []
    found = []
    for group in sorted(p for p in ours.iterdir() if p.is_dir()):
        for option in sorted(group.glob("*.yaml")):
            mine = user / group.name / option.name
            if mine.is_file():
                found.append(
                    f"{mine} is not allowed: it has the name of the shipped option "
                    f"{group.name}={option.stem}, which would win; rename it (e.g. "
                    f"{group.name}/{option.stem}_mine.yaml, then {group.name}={option.stem}_mine)"
                )
    return found
