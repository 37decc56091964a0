"""A run's config.yaml: written once, whole or not at all, and read back as written (an earlier version's keys
are brought to today's by cone_mj.resolve.config_schema.migrate, which knows the schema)."""

from __future__ import annotations

from pathlib import Path

import yaml

from cone_mj.core.checks import one_line
from cone_mj.rundir.files import CONFIG, atomic_write


def write_config(run_dir: Path, config: dict) -> None:
    """Write the resolved config, whole or not at all; refuses to replace an existing one."""
    text = yaml.safe_dump(config, sort_keys=False)
    atomic_write(Path(run_dir) / CONFIG, text.encode(), exclusive=True)


def read_config(run_dir: str | Path) -> dict:
    """The resolved config of an existing run directory; ValueError when it is not one."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ValueError(f"resume={str(run_dir)!r} is not allowed: no such run directory")
    target = run_dir / CONFIG
    if not target.is_file():
        raise ValueError(
            f"resume={str(run_dir)!r} is not allowed: it is not a cone_mj run directory (no {CONFIG})"
        )
    try:
        data = yaml.safe_load(target.read_text())
    except yaml.YAMLError as e:
        raise ValueError(f"{target} is damaged: {one_line(e)}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{target} is damaged: it is not a mapping")
    return data
