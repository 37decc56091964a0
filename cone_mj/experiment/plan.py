"""From a composed config to a `Plan`: everything one run needs, resolved and checked (SPEC §7).

Every value is checked once, by its owner: the world and task options by
WorldConfig/TaskSpec (through the task registry), the method's by its Params,
the prey by its loader, all through `cone_mj.rundir.settings` (which the read
side uses to rebuild a run's evaluator); this module checks only the runner's
own keys (schema types, generations, seed, workers, pools) and maps an owner's
`CheckError` to the config key the user typed.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from cone_mj.core import checks
from cone_mj.experiment.groups import POOLS
from cone_mj.experiment.schema import structured, to_plain
from cone_mj.rundir.config import task_tag
from cone_mj.rundir.settings import ConfigError, Setup, check, make_factory, one_line, setup
from cone_mj.tasks.spec import TaskSpec

# the parts of a config that change results (a resumed run must match them); eval, workers, render, resume do not
RESULT_KEYS = ("method", "task", "protocol", "prey", "seed", "idle_exclusion")
SEED_MAX = 2**63 - 1  # seeds travel as int64 (checkpoints, best_team.npz)
# what ray.init(address=...) accepts: an existing cluster (auto, local), its GCS (host:port) or a Ray client
_RAY_ADDRESS = re.compile(r"auto|local|(ray://)?(\[[0-9A-Fa-f:]+\]|[A-Za-z0-9][A-Za-z0-9._-]*):[0-9]{1,5}")


@dataclass(frozen=True)
class Plan(Setup):
    """A validated config, resolved into what a run needs: its Setup (method, evaluator factory, task, seed) and
    where and how long it runs."""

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
        t = self.config["task"]
        return f"{self.config['method']['name']}_{task_tag(t['name'], t['team_type'], t['task_id'])}"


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
    """Plain data checked against the schema (unknown keys, wrong types), as a plain dict."""
    from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException

    try:
        return to_plain(structured(data))
    except (ConfigAttributeError, ConfigKeyError) as e:
        raise unknown_key(e) from None
    except OmegaConfBaseException as e:
        raise ConfigError(f"{getattr(e, 'full_key', '') or 'config'}: {one_line(e)}") from None


def _warp_device(ev: dict, task: TaskSpec) -> str:
    """eval=warp's checks, before anything runs: MuJoCo Warp importable, the device there, nworld in its memory."""
    from cone_mj.evaluate import warp_device
    from cone_mj.evaluate.warp_import import import_warp

    try:
        import_warp()
        device = warp_device.resolve_device(ev["device"])
        nworld = warp_device.default_nworld(device) if ev["nworld"] is None else ev["nworld"]
        from cone_mj.world.builder import build

        model, _ = build(task.world)
        warp_device.check_nworld(model, nworld, task.world.n_robots, device)
    except checks.CheckError as e:
        raise ConfigError(str(e)) from None
    return device


def plan(cfg) -> Plan:
    """Validate a composed config (DictConfig, dataclass or dict) and resolve it; ConfigError on a bad value."""
    data = _typed(cfg if isinstance(cfg, dict) else to_plain(cfg))
    p, ev = data["protocol"], data["eval"]

    # the runner's own keys
    for key in ("generations", "n_epochs"):
        check(f"protocol.{key}", checks.integer, p[key], 1)
    check("protocol.population_scale", checks.real, p["population_scale"], 0.0, 1.0, open_low=True)
    check("seed", checks.integer, data["seed"], 0, SEED_MAX)
    check("workers", checks.integer, data["workers"], 0, null="one per core")
    check("protocol.idle_exclusion", checks.boolean, p["idle_exclusion"])
    check("idle_exclusion", checks.boolean, data["idle_exclusion"], null="the protocol's")
    check("render", checks.boolean, data["render"])
    resume = data["resume"]
    if resume is not None and not str(resume).strip():
        raise ConfigError("resume='' is not allowed: give the run directory to continue, resume=runs/<dir>")

    # where evaluations run
    check("eval.pool", checks.choice, ev["pool"], POOLS)
    if ev["pool"] == "warp":
        check("eval.workers", checks.integer, ev["workers"], 0, 0, null="this process drives the device")
    else:
        check("eval.workers", checks.integer, ev["workers"], 0 if ev["pool"] == "local" else 1, null="one per core")
    check("eval.nworld", checks.integer, ev["nworld"], 1, null="the device's default")
    for key, unset in (("device", "cpu"), ("nworld", None)):
        if ev[key] != unset and ev["pool"] != "warp":
            raise ConfigError(f"eval.{key}={ev[key]!r} is not allowed with eval={ev['pool']}: it is for eval=warp")
    check("eval.chunks_per_worker", checks.integer, ev["chunks_per_worker"], 1)
    if ev["pool"] == "local" and ev["workers"] is not None:  # the pool's own cap, before any process starts
        from cone_mj.evaluate.pools.shared import check_worker_count

        try:
            check_worker_count(ev["workers"])
        except ValueError as e:
            raise ConfigError(str(e)) from None
    if ev["address"] is not None and ev["pool"] != "ray":
        raise ConfigError(f"eval.address={ev['address']!r} is not allowed with eval={ev['pool']}: it is for eval=ray")
    if ev["address"] is not None and not _RAY_ADDRESS.fullmatch(str(ev["address"])):
        raise ConfigError(f"eval.address={ev['address']!r} is not allowed: it must be auto, local, HOST:PORT or "
                          "ray://HOST:PORT (or null: start a local Ray)")

    # the task, the prey and the method (rundir.settings: their owners check every value)
    factory = make_factory(data)
    device = _warp_device(ev, factory.spec()) if ev["pool"] == "warp" else "cpu"
    return setup(data, factory, cls=Plan, generations=p["generations"], pool=ev["pool"], workers=ev["workers"],
                 chunks_per_worker=ev["chunks_per_worker"], address=ev["address"], render=bool(data["render"]),
                 device=device, nworld=ev["nworld"])  # fmt: skip
