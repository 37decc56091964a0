"""EvaluationPool on Ray: actors that each build the evaluator once from the same picklable factory.

`RayEvaluationPool(factory, n_workers, address=...)` has the interface of
`cone_mj.evaluate.pools.local.EvaluationPool` (`evaluate(teams, seeds, context=)`,
`n_predators`, `n_epochs`, `last_stats`, `close()`). A batch is cut into
contiguous team ranges handed to idle actors and joined in order; each
evaluation carries its own seed, so results equal the local pool's on any
number of actors. `address=None` starts a local Ray with `num_cpus=n_workers`
(shut down again by `close()`); an address (`auto`, `ray://head:10001`)
connects to a running cluster, whose every node needs cone_mj installed. An address is probed first
(`ray_address.reach`): a wrong one ends in one line within `connect_timeout` seconds.
"""

from __future__ import annotations

import time

import numpy as np

from cone_mj.core import messages
from cone_mj.core.checks import last_line
from cone_mj.evaluate.pools.ray_address import CONNECT_TIMEOUT, reach
from cone_mj.evaluate.pools.shared import (
    BLAS_VARS,
    Closing,
    batch_stats,
    check_worker_count,
    chunk_bounds,
    default_workers,
)
from cone_mj.evaluate.result import EvalResult, concatenate

HEAD_CHECK = 5.0  # seconds: while a batch waits this long for a result, the head's GCS must still answer


class _Actor:
    """Holds one evaluator built from the factory."""

    def __init__(self, factory):
        self.evaluator = factory()

    def shape(self) -> tuple[int, int]:
        return int(self.evaluator.n_predators), int(self.evaluator.n_epochs)

    def node(self) -> str:
        """The Ray node this actor runs on (its id, shortened, and IP): what a lost actor's line names."""
        import ray

        return f"{ray.get_runtime_context().get_node_id()[:12]} ({ray.util.get_node_ip_address()})"

    def evaluate(self, teams, seeds):
        return self.evaluator.evaluate(teams, seeds)


class RayEvaluationPool(Closing):
    """Evaluator over Ray actors: `evaluate(teams, seeds, context=...) -> EvalResult`."""

    accepts_context = True

    def __init__(
        self,
        factory,
        n_workers: int | None = None,
        *,
        address: str | None = None,
        chunks_per_worker: int = 2,
        startup_timeout: float = 300.0,
        timeout: float | None = None,
        connect_timeout: float = CONNECT_TIMEOUT,
    ):
        try:
            import ray
        except ImportError:
            raise RuntimeError(
                "eval=ray needs Ray: pip install 'cone_mj[ray]' (or pip install 'ray>=2.9')"
            ) from None
        if n_workers is not None and (isinstance(n_workers, bool) or int(n_workers) < 1):
            raise ValueError(
                f"n_workers={n_workers!r} is not allowed for Ray: it must be >= 1 (or None: one per CPU)"
            )
        if chunks_per_worker < 1:
            raise ValueError(f"chunks_per_worker={chunks_per_worker!r} is not allowed: it must be >= 1")
        # a local Ray: as many processes as the local pool may start
        if address is None and n_workers is not None:
            check_worker_count(int(n_workers))
        self._ray, self.timeout, self.chunks_per_worker = ray, timeout, int(chunks_per_worker)
        self.last_stats: dict = {}
        self._closed, self._started_ray, self._actors = False, False, []
        self._lost: set[int] = set()  # actors whose node (or process) died: their chunks go to the others
        self.nodes: list[str] = []
        env = {"env_vars": {k: "1" for k in BLAS_VARS}}  # one BLAS thread per actor, as in the local pool
        actor_env = None
        if not ray.is_initialized():  # the job's runtime env: every worker starts single-threaded
            quiet = {"include_dashboard": False, "log_to_driver": False, "logging_level": "ERROR"}
            if address is None:
                cpus = default_workers() if n_workers is None else int(n_workers)
                # "local": a new Ray of our own, even if another is running on this machine (ray.init() alone
                # would join the latest one `ray start` left, and refuse num_cpus there)
                ray.init(address="local", num_cpus=cpus, runtime_env=env, **quiet)
            else:
                reach(address, connect_timeout)  # ray.init would retry an unreachable address for minutes
                ray.init(
                    address=address,
                    runtime_env=env,
                    **{k: v for k, v in quiet.items() if k != "include_dashboard"},
                )
            self._started_ray = True
        else:  # Ray started by the caller: give the actors the variables themselves
            actor_env = env
        cpus = max(int(ray.cluster_resources().get("CPU", 1)), 1)
        # an actor takes a CPU: the rest would wait forever
        if n_workers is not None and int(n_workers) > cpus:
            self.close()
            raise ValueError(
                f"workers={n_workers!r} is not allowed on this Ray cluster: it has {cpus} CPUs (one actor "
                "each)"
            )
        self.n_workers = cpus if n_workers is None else int(n_workers)
        actor_cls = ray.remote(num_cpus=1)(_Actor)
        options = {} if actor_env is None else {"runtime_env": actor_env}
        try:
            self._actors = [actor_cls.options(**options).remote(factory) for _ in range(self.n_workers)]
            shapes = set(ray.get([a.shape.remote() for a in self._actors], timeout=startup_timeout))
            self.nodes = ray.get([a.node.remote() for a in self._actors], timeout=startup_timeout)
        except Exception as e:
            self.close()
            raise RuntimeError(
                f"Ray evaluation actors failed to build their evaluators: {last_line(e)}"
            ) from e
        if len(shapes) != 1:
            self.close()
            raise RuntimeError(
                f"Ray actors built evaluators of different shapes (n_predators, n_epochs): {shapes}"
            )
        self.n_predators, self.n_epochs = shapes.pop()

    def evaluate(self, teams: np.ndarray, seeds: np.ndarray, context: str | None = None) -> EvalResult:
        """Evaluate a batch; `context` (e.g. "generation 3 (genotypes)") names it in errors."""
        if self._closed:
            raise RuntimeError("the Ray evaluation pool is closed")
        ray = self._ray
        teams, seeds = np.asarray(teams), np.asarray(seeds, dtype=np.uint64)
        started = time.perf_counter()
        bounds = chunk_bounds(len(teams), self.n_workers, self.chunks_per_worker)
        n_chunks = len(bounds) - 1
        todo = list(range(n_chunks))[::-1]
        idle = [a for a in range(len(self._actors)) if a not in self._lost]
        running: dict = {}  # object ref -> (actor, chunk)
        results: dict[int, EvalResult] = {}
        deadline = None if self.timeout is None else time.monotonic() + self.timeout
        while todo or running:
            while todo and idle:
                c, a = todo.pop(), idle.pop(0)
                part = slice(bounds[c], bounds[c + 1])
                running[self._actors[a].evaluate.remote(teams[part], seeds[part])] = (a, c)
            left = None if deadline is None else max(deadline - time.monotonic(), 0.0)
            ready, _ = ray.wait(
                list(running), num_returns=1, timeout=HEAD_CHECK if left is None else min(left, HEAD_CHECK)
            )
            if not ready:
                a, c = next(iter(running.values()))
                self._check_head(c, bounds, context)
                if deadline is not None and time.monotonic() >= deadline:
                    self._fail(c, bounds, context, f"timed out after {self.timeout} s")
            for ref in ready:
                a, c = running.pop(ref)
                try:
                    results[c] = ray.get(ref)
                except Exception as e:
                    if not self._node_lost(a, c, bounds, context, e):
                        self._fail(c, bounds, context, "failed", last_line(e), e)
                    todo.append(c)  # the same teams and seeds again, on an actor left: the same results
                    continue
                idle.append(a)
        result = results[0] if len(teams) == 0 else concatenate([results[c] for c in range(n_chunks)])
        self.last_stats = batch_stats(len(teams), time.perf_counter() - started)
        return result

    def _node_lost(self, a: int, c: int, bounds, context, error) -> bool:
        """An actor that died (its node lost, or its process killed): True, after one line, when others are
        left to evaluate its chunk again; False (the batch fails, naming the node) when it was the last."""
        if not isinstance(error, self._ray.exceptions.RayActorError):
            return False
        self._check_head(c, bounds, context)
        self._lost.add(a)
        left = len(self._actors) - len(self._lost)
        where = (
            f"Ray actor {a} on node {self.nodes[a]} was lost (its node or process died) while evaluating "
            "teams "
        )
        where += f"{bounds[c]}-{bounds[c + 1] - 1} "
        where += f"of {context or 'the batch'}"
        if left == 0:
            self._fail(c, bounds, context, "failed", f"{where}, and no actor is left", error)
        messages.warning(
            f"{where}: they are evaluated again on the {left} actor{'s' * (left > 1)} left (the same results)"
        )
        return True

    def _check_head(self, c: int, bounds, context) -> None:
        """Stop the batch in one line when the cluster's head (its GCS) no longer answers: Ray itself would
        end this process a minute later (gcs_rpc_server_reconnect_timeout_s) with a line of its own."""
        try:
            gcs = self._ray.get_runtime_context().gcs_address
        except Exception:  # Ray Client: no GCS address to probe
            return
        try:
            reach(gcs, HEAD_CHECK)
        except RuntimeError:
            self._fail(
                c,
                bounds,
                context,
                "failed",
                f"the Ray cluster's head went away (its GCS at {gcs} does not answer)",
            )

    def _fail(self, c, bounds, context, what, reason: str = "", cause=None):
        self.close()
        message = (
            f"Ray evaluation actor {what} while evaluating teams {bounds[c]}-{bounds[c + 1] - 1} of "
            f"{context or 'the batch'}"
        )
        raise RuntimeError(message + (f": {reason}" if reason else "")) from cause

    def close(self) -> None:
        """Release the actors and, if this pool started Ray, shut it down (idempotent)."""
        if self._closed:
            return
        self._closed = True
        ray = self._ray
        for actor in self._actors:
            try:
                ray.kill(actor)
            except Exception:
                pass
        self._actors = []
        if self._started_ray and ray.is_initialized():
            ray.shutdown()
