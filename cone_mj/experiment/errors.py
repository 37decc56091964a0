"""One line for every way a command line can be wrong: Hydra's composition errors and the planner's, told from
the exceptions' own fields (the group's options, OmegaConf's key, the schema's type), never from their text.
"""

from __future__ import annotations

from cone_mj.core import messages
from cone_mj.core.checks import error_line, one_line

PROG = messages.PROG  # the program name of cone-mj's own lines (stopping, job)


class UsageError(ValueError):
    """A bad command line (one line)."""


def report(message: str, code: int = 2) -> int:
    """Print one line `cone-mj: error: ...`; return the exit code (2: a bad command line, 1: a failed run)."""
    messages.error(message)
    return code


def override_value(overrides: list[str], key: str) -> str | None:
    """The value `key` gets from the overrides: the last one wins, as in Hydra (`workers=0 workers=a`: a)."""
    for o in reversed(overrides):
        k, sep, v = o.partition("=")
        if sep and k.lstrip("+~") == key:
            return v
    return None


def _type_reason(key: str, value: str | None) -> str:
    """Why a value does not fit the schema's type of `key`, from the schema itself."""
    from cone_mj.experiment.schema import field_type

    kind = field_type(key) or ""
    if value in ("null", "~") and "None" not in kind:
        return "it must not be null"
    for name, reason in (
        ("bool", "it must be true or false"),
        ("int", "it must be an integer"),
        ("float", "it must be a number"),
        ("str", "it must be text"),
    ):
        if name in kind:
            return reason
    return "it does not fit the schema"


def _yaml_error(e: BaseException) -> str | None:
    """One line for a config file that is not valid YAML (PyYAML's error anywhere in the chain), else None."""
    import yaml

    seen = set()
    while e is not None and id(e) not in seen:
        seen.add(id(e))
        if isinstance(e, yaml.MarkedYAMLError) and e.problem_mark is not None:
            mark = e.problem_mark
            return (
                f"{mark.name}: not valid YAML: {e.problem} (line {mark.line + 1}, column {mark.column + 1}); "
                "fix the file or remove it from --config-dir"
            )
        if isinstance(e, yaml.YAMLError):
            return f"a config file is not valid YAML: {error_line(e)}"
        e = e.__cause__ or e.__context__
    return None


def hydra_error(e: BaseException, overrides: list[str]) -> str:
    """One line for an exception of Hydra's composition or of the planner, from its attributes."""
    from hydra.errors import (
        ConfigCompositionException,
        HydraException,
        MissingConfigException,
        OverrideParseException,
    )
    from omegaconf.errors import ConfigAttributeError, ConfigKeyError, ValidationError

    from cone_mj.experiment.groups import group_options, ordered
    from cone_mj.experiment.plan import ConfigError, unknown_key
    from cone_mj.experiment.schema import allowed_keys

    if isinstance(e, ConfigError):
        return str(e)
    if isinstance(e, OverrideParseException):
        return f"cannot read the overrides: {one_line(e)}"
    if isinstance(e, MissingConfigException) and e.missing_cfg_file and "/" in e.missing_cfg_file:
        group, _, option = e.missing_cfg_file.rpartition("/")
        options = ordered(group, e.options or group_options(group))  # a list (logger=[a,b]) names no options
        allowed = f"choose one of {', '.join(options)}" if options else f"there is no config group {group!r}"
        if group.startswith("hydra/"):
            allowed += " (other launchers and sweepers are plugins to install: see docs/scaling.md)"
        return f"{group}={option} is not allowed: {allowed}"
    bad_yaml = _yaml_error(e)
    if bad_yaml is not None:
        return bad_yaml
    cause = e.__cause__ or e.__context__  # Hydra chains a config file's own error as the context
    if isinstance(cause, (ConfigAttributeError, ConfigKeyError)) and getattr(cause, "full_key", None):
        key = str(cause.full_key)
        if allowed_keys(key.rpartition(".")[0]) is None:  # method.params / task.options: a new entry needs +
            value = override_value(overrides, key) or "VALUE"
            return f"{key} is not set: add a new entry with +{key}={value}"
        return str(unknown_key(cause))
    if isinstance(cause, ValidationError) and getattr(cause, "full_key", None):
        key = str(cause.full_key)
        value = override_value(overrides, key)
        shown = value if value is not None else repr(cause.value)
        return f"{key}={shown} is not allowed: {_type_reason(key, value)}"
    if isinstance(e, ConfigCompositionException):
        set_already = appended_over_a_set_parameter(overrides)
        if set_already is not None:
            return set_already
    if isinstance(e, HydraException):
        return one_line(e)
    raise e


def appended_over_a_set_parameter(overrides: list[str]) -> str | None:
    """One line for `+method.params.KEY=V` where the chosen method's conf file already sets KEY (Hydra refuses
    to append over it in a line that names no fix, and its exception has no fields): drop the `+`."""
    from omegaconf import OmegaConf

    from cone_mj.core.paths import CONFIG_NAME, conf_dir

    def plain(path):
        return OmegaConf.to_container(OmegaConf.load(path)) if path.is_file() else {}

    chosen = next(
        (
            d["method"]
            for d in plain(conf_dir() / f"{CONFIG_NAME}.yaml")["defaults"]
            if isinstance(d, dict) and "method" in d
        ),
        "",
    )
    for method in (override_value(overrides, "method") or chosen).split(","):  # a sweep's a,b too
        params = plain(conf_dir() / "method" / f"{method}.yaml").get("params") or {}
        for o in overrides:
            k, sep, v = o.partition("=")
            name = k.removeprefix("+method.params.")
            if sep and name != k and name in params:
                return (
                    f"method.params.{name} is already set by method={method} (to {params[name]}): "
                    f"override it without the +, method.params.{name}={v}"
                )
    return None
