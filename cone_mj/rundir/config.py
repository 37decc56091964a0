"""A run's config.yaml: written once, read back, and an earlier version's config brought to today's keys.

`migrate` is what lets the read side rebuild a run of any earlier version without the runner's schema: it
renames the keys that were renamed and fills the keys a run's evaluations depend on that an earlier version
did not write, with the value those runs ran with (the schema's default then and now; a test holds them equal).
"""

from __future__ import annotations

from pathlib import Path

import yaml

from cone_mj.core.checks import one_line
from cone_mj.rundir.files import CONFIG, atomic_write

# keys an earlier config.yaml may lack -> the value such a run ran with (= cone_mj.experiment.schema's default)
FILLED = {
    "method": {"population_size": None, "params": {}},
    "task": {"team_type": 2, "task_id": None, "options": {}},
    "protocol": {"population_scale": 1.0, "idle_exclusion": False, "approach_weight": 0.0, "approach_rule": "kth",
                 "physics": "wheels", "method_params": {}},
    "prey": {"name": "evolved", "file": None},
}
FILLED_TOP = {"seed": 0, "idle_exclusion": None}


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
        raise ValueError(f"resume={str(run_dir)!r} is not allowed: it is not a cone_mj run directory (no {CONFIG})")
    try:
        data = yaml.safe_load(target.read_text())
    except yaml.YAMLError as e:
        raise ValueError(f"{target} is damaged: {one_line(e)}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{target} is damaged: it is not a mapping")
    return data


def migrate(data: dict) -> dict:
    """A config written by an earlier version, in today's keys (eval.backend is now eval.pool; FILLED keys it
    lacks get the value its run ran with); a config of this version comes back equal."""
    data = dict(data)
    ev = data.get("eval")
    if isinstance(ev, dict) and "backend" in ev and "pool" not in ev:
        data["eval"] = {("pool" if k == "backend" else k): v for k, v in ev.items()}
    for group, keys in FILLED.items():
        node = data.get(group)
        if isinstance(node, dict) and any(k not in node for k in keys):
            data[group] = {**node, **{k: v for k, v in keys.items() if k not in node}}
    for key, value in FILLED_TOP.items():
        data.setdefault(key, value)
    return data


def task_tag(task) -> str:
    """Short task name for run directories (team2, val1, ...): the family's short name and the value of its own
    selector key in `task` (a config's task node); the name alone without one."""
    from cone_mj.tasks.registry import TASKS

    name = task["name"]
    if name not in TASKS:
        return str(name)
    family = TASKS[name]
    return family.tag(task.get(family.selector))
