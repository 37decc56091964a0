"""What identifies a run's result, once: the config keys that change it (`RESULT_KEYS`). The runner's resume
check, the read side's identity columns, the tidy rebuild's checks and a campaign's job keys follow it."""

from __future__ import annotations

from cone_mj.resolve.task import task_tag

# the parts of a config that change results (a resumed run must match them); not eval, workers, render, resume
RESULT_KEYS = ("method", "task", "protocol", "prey", "seed", "idle_exclusion")
# the result keys as the read side's identity columns: a group's name and the fields a report splits it by
RESULT_COLUMNS = (
    "method",
    "task",
    "team_type",
    "task_id",
    "task_tag",
    "protocol",
    "physics",
    "prey",
    "seed",
    "idle_exclusion",
    "approach_weight",
    "approach_rule",
)
DEFAULT_APPROACH_RULE = "kth"  # runs written before protocol.approach_rule existed


def result_columns(config: dict) -> dict:
    """The RESULT_COLUMNS of a run's config (its task's selectors team_type and task_id, None when absent)."""
    from cone_mj.resolve.task import physics

    t, p = config["task"], config["protocol"]
    idle, prey = config.get("idle_exclusion"), config.get("prey")
    return {
        "method": config["method"]["name"],
        "task": t["name"],
        "team_type": t.get("team_type"),
        "task_id": t.get("task_id"),
        "task_tag": task_tag(t),
        "protocol": p["name"],
        "physics": physics(config)[0],
        "prey": prey.get("name") if isinstance(prey, dict) else prey,
        "seed": config["seed"],
        "idle_exclusion": bool(p.get("idle_exclusion") if idle is None else idle),
        "approach_weight": p.get("approach_weight"),
        "approach_rule": p.get("approach_rule", DEFAULT_APPROACH_RULE),
    }


METHOD_PARAMS = "method.params."  # the prefix of a method parameter's identity column


def method_param(config: dict, name: str):
    """The value of method parameter `name` a run used: its config's, else what the name fixes or the Params
    default (credit: focal for a config written before conf/method gave participations), None for a method
    without the parameter (CNE has no credit) or one cone_mj does not know."""
    import dataclasses

    from cone_mj.evo import registry

    method = config["method"]
    params = method.get("params") or {}
    if name in params:
        return params[name]
    try:
        entry = registry.get(method["name"])
    except ValueError:
        return None
    if name in entry.fixed:
        return entry.fixed[name]
    field = {f.name: f for f in dataclasses.fields(entry.Params)}.get(name)
    return None if field is None or field.default is dataclasses.MISSING else field.default


def job_key(config: dict) -> tuple:
    """What a campaign tells its jobs apart by, of the result keys: the method and the parameters given, the
    seed, the task tag, the protocol and its generations (credit=participations is another job)."""
    params = tuple(sorted((str(k), str(v)) for k, v in dict(config["method"].get("params") or {}).items()))
    if config.get("outside"):  # an outside algorithm's budget is its own setting (IPPO's steps=)
        params += (("outside.budget", str(config["outside"].get("budget"))),)
    return (
        config["method"]["name"],
        int(config["seed"]),
        task_tag(config["task"]),
        config["protocol"]["name"],
        int(config["protocol"]["generations"]),
        params,
    )
