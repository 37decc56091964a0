"""The command line as cone-mj reads it before Hydra runs (docs/architecture.md, the command line and Hydra).

Hydra reads the same words itself, from the process's sys.argv, which cone-mj never rewrites; cone-mj only
looks at them for what is settled before Hydra starts: its own words (`--version`, `resume=` with any path a
shell gives, which Hydra's grammar cannot hold) and the refusals Hydra would give in many lines or not at all.
An override is a word Hydra's own override parser reads as one (or a `key=value` it cannot read: a bad one).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from cone_mj.experiment.errors import override_value

MULTIRUN_FLAGS = ("-m", "--multirun")
# Hydra's flags that show one job, run none
SHOWS = (
    "--cfg",
    "-c",
    "--info",
    "-i",
    "--shell-completion",
    "-sc",
)
CONFIG_DIR = ("--config-dir", "-cd")


def _is_override(word: str) -> bool:
    """True for a word Hydra's override parser reads as an override, or a `key=value` it cannot (bad)."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    if word.startswith("-"):
        return False
    try:
        OverridesParser.create().parse_override(word)
    except HydraException:
        return "=" in word  # not a flag's value (`--cfg job`, `--config-dir DIR`): an override Hydra refuses
    return True


@dataclass(frozen=True)
class Command:
    """The words of one command line (without the program's name)."""

    words: tuple[str, ...]

    @cached_property
    def overrides(self) -> list[str]:
        """The overrides, in the order given."""
        return [w for w in self.words if _is_override(w)]

    def flag(self, names: tuple[str, ...]) -> str | None:
        """The first of the flags `names` on the command line, as typed, or None."""
        return next((w for w in self.words if w in names), None)

    def value(self, key: str) -> str | None:
        """The value the overrides give `key` (the last one wins, as in Hydra), or None."""
        return override_value(self.overrides, key)

    def config_dirs(self) -> list[str]:
        """The directories given with --config-dir / -cd (DIR or =DIR)."""
        words, dirs = self.words, []
        for i, w in enumerate(words):
            if w in CONFIG_DIR and i + 1 < len(words):
                dirs.append(words[i + 1])
            elif w.partition("=")[0] in CONFIG_DIR and "=" in w:
                dirs.append(w.partition("=")[2])
        return dirs

    def flag_between_overrides(self) -> str | None:
        """A flag given between two overrides, or None: Hydra's parser takes the overrides as one run of words
        (`cone-mj seed=1 -m method=a,b` would end in its usage text)."""
        at = [i for i, w in enumerate(self.words) if w in self.overrides]
        inside = self.words[at[0] + 1 : at[-1]] if at else ()
        return next((w for w in inside if w.startswith("-")), None)

    def flags_first(self) -> list[str]:
        """The same words, the flags first (each with the words after it that are not overrides: its
        value)."""
        flags, overrides, of_flag = [], [], False
        for w in self.words:
            of_flag = w.startswith("-") or (of_flag and w not in self.overrides)
            (flags if of_flag else overrides).append(w)
        return flags + overrides
