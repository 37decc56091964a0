"""A config value that is not allowed, as one line naming the config key the user typed: `ConfigError`, and
`check`, which runs an owner's check (core.checks) under that key. The planner, the pools' and the loggers'
checks and the read side's rebuild of a run all refuse with it."""

from __future__ import annotations

from cone_mj.core import checks


class ConfigError(ValueError):
    """A config value that is not allowed; the message is one line naming the value and what is allowed."""


def check(key: str, fn, *args, **kwargs):
    """Run one check of core.checks under the config key `key`; ConfigError (one line) when it fails."""
    try:
        return fn(key, *args, **kwargs)
    except checks.CheckError as e:
        raise ConfigError(str(e)) from None
