"""What eval= may choose (conf/eval/<name>.yaml): one table, name -> a `PoolChoice`, its checks of the eval.*
keys and how to build its pool (cone_mj.evaluate.pools), read by the config groups (groups.py), the planner
(plan.py) and the runner (run.py). The worker count is checked here, once a run, before any process starts."""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

from cone_mj.core import checks
from cone_mj.evaluate.warp_device import WARP_PACKAGES  # a name only: importing it loads no Warp
from cone_mj.resolve.config_error import ConfigError, check

# what ray.init(address=...) accepts: an existing cluster (auto, local), its GCS (host:port) or a Ray client
_RAY_ADDRESS = re.compile(r"auto|local|(ray://)?(\[[0-9A-Fa-f:]+\]|[A-Za-z0-9][A-Za-z0-9._-]*):[0-9]{1,5}")
# the eval.* keys that one pool reads, with their unset value
_OWN_KEYS = {"address": ("ray", None), "device": ("warp", "cpu"), "nworld": ("warp", None)}


def _capped(workers) -> None:
    """At most MAX_WORKERS_PER_CORE processes per core here (the cap of the local pool and of a local Ray)."""
    from cone_mj.evaluate.pools.shared import check_worker_count

    if workers is not None:
        try:
            check_worker_count(workers)
        except ValueError as e:
            raise ConfigError(str(e)) from None


def _local(ev: dict) -> None:
    check("eval.workers", checks.integer, ev["workers"], 0, null="one per core")
    _capped(ev["workers"])


def _ray(ev: dict) -> None:
    check("eval.workers", checks.integer, ev["workers"], 1, null="one per core")
    if ev["address"] is None:  # a local Ray starts its actors on this machine
        _capped(ev["workers"])
    elif not _RAY_ADDRESS.fullmatch(str(ev["address"])):
        raise ConfigError(
            f"eval.address={ev['address']!r} is not allowed: it must be auto, local, HOST:PORT or "
            "ray://HOST:PORT (or null: start a local Ray)"
        )


def _warp(ev: dict) -> None:
    check("eval.workers", checks.integer, ev["workers"], 0, 0, null="this process drives the device")


def _warp_device(ev: dict, task) -> dict:
    """MuJoCo Warp importable, the device there, nworld in its memory: checked before anything runs."""
    from cone_mj.evaluate import warp_device
    from cone_mj.evaluate.warp_import import import_warp
    from cone_mj.world.builder import build

    try:
        import_warp()
        device = warp_device.resolve_device(ev["device"])
        nworld = warp_device.default_nworld(device) if ev["nworld"] is None else ev["nworld"]
        model, _ = build(task.world)
        warp_device.check_nworld(model, nworld, task.world.n_robots, device)
    except checks.CheckError as e:
        raise ConfigError(str(e)) from None
    return {"device": device}


def _build_local(plan):
    from cone_mj.evaluate.pools.local import EvaluationPool

    return EvaluationPool(plan.factory, n_workers=plan.workers, chunks_per_worker=plan.chunks_per_worker)


def _build_ray(plan):
    from cone_mj.evaluate.pools.ray import RayEvaluationPool

    return RayEvaluationPool(
        plan.factory, n_workers=plan.workers, address=plan.address, chunks_per_worker=plan.chunks_per_worker
    )


def _build_warp(plan):
    from cone_mj.evaluate.pools.warp import WarpEvaluationPool

    return WarpEvaluationPool(plan.factory, device=plan.device, nworld=plan.nworld)


@dataclass(frozen=True)
class PoolChoice:
    """A choice of where evaluations run: `check(eval)` checks the eval.* keys its pool reads, `resolve(eval,
    task)` the Plan fields it needs the task for (warp: the device), `build(plan)` starts the pool."""

    name: str
    check: Callable[[dict], None]
    build: Callable[[object], object]
    resolve: Callable[[dict, object], dict] = lambda ev, task: {}
    packages: tuple[str, ...] = ()  # its packages beyond core.versions.VERSIONED (versions.json)


POOLS = {  # listing order: the local process pool, Ray actors, MuJoCo Warp (cone_mj.evaluate.pools.*)
    "local": PoolChoice("local", _local, _build_local),
    "ray": PoolChoice("ray", _ray, _build_ray),
    "warp": PoolChoice("warp", _warp, _build_warp, _warp_device, packages=WARP_PACKAGES),
}


def checked_pool(ev: dict) -> PoolChoice:
    """The choice eval= names, with the keys every pool shares checked and no key of another pool set."""
    check("eval.pool", checks.choice, ev["pool"], tuple(POOLS))
    check("eval.nworld", checks.integer, ev["nworld"], 1, null="the device's default")
    for key, (owner, unset) in _OWN_KEYS.items():
        if ev[key] != unset and ev["pool"] != owner:
            raise ConfigError(
                f"eval.{key}={ev[key]!r} is not allowed with eval={ev['pool']}: it is for eval={owner}"
            )
    check("eval.chunks_per_worker", checks.integer, ev["chunks_per_worker"], 1)
    pool = POOLS[ev["pool"]]
    pool.check(ev)
    return pool
