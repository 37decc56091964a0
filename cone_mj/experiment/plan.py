"""From a composed config to a `Plan`: everything one run needs, resolved and checked (SPEC §7).

Every value is checked once, by its owner: the keys and their types by the
schema, the world and task options by WorldConfig/TaskSpec (through the task
registry), the method's by its Params, the prey by its loader, all through
`cone_mj.resolve` (which the read side uses to rebuild a run's evaluator),
the pool by its entry in `experiment/pool_choice.py`; this module checks only
the runner's own keys (generations, seed, workers) and maps an owner's
`CheckError` to the config key the user typed.
"""

from __future__ import annotations

from dataclasses import dataclass

from cone_mj.analysis.identity import RESULT_KEYS
from cone_mj.core import checks
from cone_mj.core.checks import one_line
from cone_mj.experiment import loggers
from cone_mj.experiment.pool_choice import checked_pool
from cone_mj.resolve.config_error import ConfigError, check
from cone_mj.resolve.config_schema import to_plain, typed
from cone_mj.resolve.setup import Setup, resolved
from cone_mj.resolve.task import make_factory, task_tag

# sizes a researcher would not reach (docs/protocols.md): beyond them a run or a generation never ends
SIZE_MAX = {"generations": 1_000_000, "n_epochs": 10_000}  # 2,000 and 1,000 x the paper's 500 and 10


@dataclass(frozen=True)
class Plan(Setup):
    """A validated config, resolved into what a run needs: its Setup (method, evaluator factory, task, seed)
    and where and how long it runs."""

    generations: int = 0
    pool: str = "local"  # where evaluations run: local | ray | warp
    workers: int | None = None
    chunks_per_worker: int = 2
    address: str | None = None
    render: bool = True  # curves.png, capture.mp4 and capture.png at the end of the run
    device: str = "cpu"  # eval=warp: the Warp device (checked: cpu, cuda:N)
    nworld: int | None = None  # eval=warp: worlds per device batch (null: the device's default)

    @property
    def fingerprint(self) -> dict:
        """The result-affecting part of the config: a resumed run must match it."""
        return {k: self.config[k] for k in RESULT_KEYS}

    @property
    def label(self) -> str:
        return f"{self.config['method']['name']}_{task_tag(self.config['task'])}"


def unknown_key(error) -> ConfigError:
    """An OmegaConf error for a key the schema does not have, as one line listing the keys it has."""
    import difflib

    from cone_mj.experiment.schema import allowed_keys

    key = str(getattr(error, "full_key", "") or "")
    parent, _, leaf = key.rpartition(".")
    allowed = allowed_keys(parent) or []
    close = difflib.get_close_matches(leaf, allowed, n=1)
    hint = f" (did you mean {(parent + '.') if parent else ''}{close[0]}?)" if close else ""
    where = f"of {parent} " if parent else ""
    return ConfigError(f"unknown key {key}{hint}: the keys {where}are {', '.join(allowed)}")


def _typed(data) -> dict:
    """Plain data checked against the schema (unknown keys, wrong types), as a plain dict in today's keys."""
    from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException

    try:
        return typed(data)
    except (ConfigAttributeError, ConfigKeyError) as e:
        raise unknown_key(e) from None
    except OmegaConfBaseException as e:
        raise ConfigError(f"{getattr(e, 'full_key', '') or 'config'}: {one_line(e)}") from None


def check_runner_keys(data: dict) -> None:
    """The runner's own keys: how long and from which seed the run goes, what it draws at the end."""
    p = data["protocol"]
    for key, most in SIZE_MAX.items():
        check(f"protocol.{key}", checks.integer, p[key], 1, most)
    check("protocol.population_scale", checks.real, p["population_scale"], 0.0, 1.0, open_low=True)
    check("seed", checks.run_seed, data["seed"])
    check("workers", checks.integer, data["workers"], 0, null="one per core")
    check("protocol.idle_exclusion", checks.boolean, p["idle_exclusion"])
    check("idle_exclusion", checks.boolean, data["idle_exclusion"], null="the protocol's")
    check("render", checks.boolean, data["render"])
    loggers.check(data)  # logger.* (conf/logger/)
    resume = data["resume"]
    if resume is not None and not str(resume).strip():
        raise ConfigError("resume='' is not allowed: give the run directory to continue, resume=runs/<dir>")


def plan(cfg) -> Plan:
    """A composed config (DictConfig, dataclass or dict), checked and resolved; ConfigError on a bad value."""
    data = _typed(cfg if isinstance(cfg, dict) else to_plain(cfg))
    ev = data["eval"]
    check_runner_keys(data)
    pool = checked_pool(ev)  # where evaluations run (experiment/pool_choice.py)
    factory = make_factory(data)  # the task and the prey (resolve/task.py)
    placed = pool.resolve(ev, factory.spec())  # what the pool needs the task for (warp: the device)
    setup = resolved(data, factory)  # then the method, its Params built once (resolve/method_params.py)
    return Plan(
        **vars(setup),  # the Setup's fields, then where and how long the run goes
        generations=data["protocol"]["generations"],
        pool=pool.name,
        workers=ev["workers"],
        chunks_per_worker=ev["chunks_per_worker"],
        address=ev["address"],
        render=bool(data["render"]),
        nworld=ev["nworld"],
        **placed,
    )
