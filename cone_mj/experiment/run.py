"""One run: evaluator pool + method + trainer, writing the run directory (SPEC §8).

Files of a run directory (see `rundir`): `config.yaml` (resolved config),
`metrics.csv` (a row per generation, flushed as it ends), `best_team.npz`
(the run's best team so far, rewritten each generation), `checkpoint/`
(state.npz + state.json, every generation) and, at the end, `summary.json`, then (unless render=false)
`curves.png` (fitness and capture fitness per generation), `capture.mp4` (the best team on one held-out
lifetime, top view, the capture marked) and `capture.png` (its first capture's frame). The three are drawn
after summary.json is complete: a drawing that fails costs one warning line, never the run.
After each generation the checkpoint is committed first, then the metrics row
is appended, so a run killed at any instant resumes from its last complete
generation and ends with the same metrics and best team as an uninterrupted run.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from cone_mj import rundir
from cone_mj.core import messages
from cone_mj.core.checks import error_line
from cone_mj.core.progress import Progress
from cone_mj.evaluate.pools.local import refuse_in_a_starting_worker
from cone_mj.experiment import loggers, stopping
from cone_mj.experiment.plan import Plan
from cone_mj.experiment.pool_choice import POOLS
from cone_mj.experiment.summary import finish
from cone_mj.rundir import best_team, checkpoint, metrics


class RunError(RuntimeError):
    """A run that could not start its evaluation backend, or stopped part-way (one line, for the user)."""


class RunBusy(RunError):
    """Another process runs this directory: nothing of it may be touched (one line)."""


def make_pool(plan: Plan):
    """Where the plan's evaluations run: its entry of the pool table (local processes, Ray actors, a Warp
    device)."""
    return POOLS[plan.pool].build(plan)


def _check_fresh(run_dir: Path) -> None:
    if rundir.holds_run(run_dir):
        raise ValueError(
            f"run directory {run_dir} already holds a run; a new run never reuses one "
            f"(continue it with {stopping.resume_command(run_dir)})"
        )


def run_experiment(
    plan: Plan, run_dir: str | Path, *, resume: bool = False, out=None, progress: bool | None = None
):
    """Run (or, with resume=True, continue) the planned run in `run_dir`; return the summary dict.

    `out` receives the start line (default stdout); `progress` forces the progress bar on or off
    (None: only when stderr is a terminal). The run directory is locked for the whole run: a second
    process on it stops at once with a RunError, before it reads or writes anything.
    """
    refuse_in_a_starting_worker()  # an unguarded script's worker: one line, before it touches the run
    run_dir = Path(run_dir)
    if resume:
        rundir.read_config(run_dir)  # one line when it is not a run directory
    else:
        run_dir.mkdir(parents=True, exist_ok=True)
    try:
        with rundir.lock(run_dir):
            return _run(plan, run_dir, resume, sys.stdout if out is None else out, progress)
    except rundir.Busy as e:
        raise RunBusy(str(e)) from None
    except OSError as e:  # a full disk, a read-only folder: every file keeps its last complete state
        where = e.filename or run_dir
        if not resume and rundir.only_hydra_files(run_dir):  # no run file was written: nothing to continue
            raise RunError(
                f"cannot write {where}: {e.strerror or e}; nothing of the run was kept: fix that and "
                "start it again"
            ) from None
        raise RunError(
            f"cannot write {where}: {e.strerror or e}; the run stopped at its last complete generation "
            f"(continue it with {stopping.resume_command(run_dir)} once that is fixed)"
        ) from None


def _run(plan: Plan, run_dir: Path, resume: bool, out, progress):
    """run_experiment with the run directory locked."""
    started = time.perf_counter()
    ck_dir = run_dir / rundir.CHECKPOINT
    method = plan.make_method()
    runner: dict = {
        "generation": 0,
        "metrics_rows": 0,
        "columns": None,
        "last_row": "",
        "elapsed": 0.0,
        "segments": 0,
    }
    if resume:
        changed = rundir.version_changes(run_dir)
        if changed:
            messages.warning(
                f"{run_dir} was started with other versions ({', '.join(changed)}): the resumed generations "
                "may differ from those of an uninterrupted run"
            )
        saved = rundir.read_config(run_dir)
        before = (saved.get("eval") or {}).get("pool", "local")
        # local and ray run the same C MuJoCo; warp is float32
        if (before == "warp") != (plan.pool == "warp"):
            messages.warning(
                f"{run_dir} ran on eval={before}, it continues on eval={plan.pool}: another physics engine "
                "(C MuJoCo or float32 MuJoCo Warp), so the resumed generations agree with an uninterrupted "
                "run statistically, not bit for bit"
            )
        diff = checkpoint.first_difference({k: saved.get(k) for k in plan.fingerprint}, plan.fingerprint)
        if diff:
            raise checkpoint.CheckpointError(
                f"run directory {run_dir}: config.yaml differs from the run's plan at {diff}"
            )
        loaded = checkpoint.load(ck_dir)
        if loaded is not None:
            state, runner = loaded
            theirs = runner.get("fingerprint")
            diff = (
                checkpoint.first_difference(theirs, plan.fingerprint)
                if isinstance(theirs, dict)
                else "<missing>"
            )
            if diff:
                raise checkpoint.CheckpointError(
                    f"checkpoint {ck_dir} belongs to another run (its config differs at {diff})"
                )
            try:
                method.load_state_dict(state)
            except (ValueError, KeyError, TypeError) as e:
                raise checkpoint.CheckpointError(f"checkpoint {ck_dir} does not fit this run: {e}") from None
            if method.state.generation != runner.get("generation"):
                raise checkpoint.CheckpointError(
                    f"checkpoint {ck_dir} is damaged: generation counters disagree"
                )
        elif (run_dir / rundir.METRICS).exists() and len(metrics.read(run_dir / rundir.METRICS)) > 0:
            raise checkpoint.CheckpointError(
                f"run directory {run_dir} is damaged: metrics.csv has generations but there is no checkpoint"
            )
    else:
        _check_fresh(run_dir)

    done = method.state.generation
    metrics_file = None
    if runner["columns"] is not None:
        try:
            metrics_file = metrics.MetricsFile.reopen(
                run_dir / rundir.METRICS, runner["columns"], runner["metrics_rows"], runner["last_row"]
            )
        except ValueError as e:
            raise checkpoint.CheckpointError(str(e)) from None
    prior_elapsed = float(runner.get("elapsed", 0.0))
    segments = int(runner.get("segments", 0)) + 1
    if plan.generations - done <= 0:
        print(f"cone-mj: {run_dir} already finished all {plan.generations} generations", file=out)
        return loggers.start(plan.config, run_dir, True).finish(
            finish(plan, run_dir, method, prior_elapsed, segments - 1)
        )

    try:  # before anything is written: a backend that cannot start leaves no run behind
        pool = make_pool(plan)
    except Exception as e:
        raise RunError(f"eval={plan.pool}: the evaluation backend did not start: {error_line(e)}") from e
    logs = loggers.Loggers({})
    try:
        if not resume:
            rundir.write_config(run_dir, plan.config)
        # stopped before it wrote them
        if not resume or (done == 0 and not (run_dir / rundir.VERSIONS).exists()):
            rundir.write_versions(run_dir, POOLS[plan.pool].packages)
        logs = loggers.start(plan.config, run_dir, resume)  # after config.yaml: mirrors of the run's files
        _train(
            plan,
            run_dir,
            method,
            pool,
            resume,
            runner,
            metrics_file,
            started,
            prior_elapsed,
            segments,
            out,
            progress,
            logs,
        )
    except BaseException:
        logs.close(False)
        raise
    finally:
        pool.close()
    return logs.finish(
        finish(plan, run_dir, method, prior_elapsed + (time.perf_counter() - started), segments)
    )


def _train(
    plan: Plan,
    run_dir: Path,
    method,
    pool,
    resume: bool,
    runner: dict,
    metrics_file,
    started: float,
    prior_elapsed: float,
    segments: int,
    out,
    progress,
    logs,
) -> None:
    """The generations left, each committed (checkpoint, metrics row, best team) as it ends."""
    ck_dir = run_dir / rundir.CHECKPOINT
    done, p = method.state.generation, method.params
    task_name = plan.task.name
    what = "resuming" if resume else "running"
    prey = plan.config["prey"]["name"] if plan.config["prey"]["file"] is None else plan.config["prey"]["file"]
    w = plan.task.approach_weight
    approach = f"approach weight {w:g} ({plan.task.approach_rule}), " if w else ""
    print(
        f"cone-mj: {what} {plan.method} on {task_name} (protocol {plan.config['protocol']['name']}, "
        f"{prey} prey), "
        f"{'idle exclusion on, ' if plan.task.idle_exclusion else ''}"
        f"{approach}"
        f"{plan.task.world.physics} physics, seed {plan.seed}, population {p.population_size} x "
        f"{p.n_predators}, "
        f"{p.evaluations_per_generation} evaluations per generation, generations "
        f"{done}-{plan.generations - 1}, "
        f"eval={plan.pool}, "
        + (
            f"device={plan.device}"
            if plan.pool == "warp"
            else f"workers={'auto' if plan.workers is None else plan.workers}"
        ),
        file=out,
        flush=True,
    )
    # off a terminal: a line per generation in out
    bar = Progress(plan.generations, done, enabled=progress, log=out)
    state = {"columns": runner["columns"], "metrics": metrics_file}

    def on_generation(record: dict, m) -> None:
        record["run_best_fitness"] = m.state.run_best_fitness
        record["elapsed"] = prior_elapsed + (time.perf_counter() - started)
        flat = metrics.flatten(record, m.n_populations)
        if state["columns"] is None:
            state["columns"] = list(flat)
        line = metrics.format_row(flat, state["columns"])
        rows = (state["metrics"].rows if state["metrics"] is not None else 0) + 1
        checkpoint.save(
            ck_dir,
            m.state_dict(),
            {
                "generation": m.state.generation,
                "metrics_rows": rows,
                "columns": state["columns"],
                "last_row": line,
                "elapsed": record["elapsed"],
                "segments": segments,
                "fingerprint": plan.fingerprint,
            },
        )
        if state["metrics"] is None:
            state["metrics"] = metrics.MetricsFile.create(run_dir / rundir.METRICS, state["columns"])
        state["metrics"].append(line)
        best_team.write_best_team(run_dir, plan, m)
        logs.generation(flat)  # a copy of the row just committed (a failing logger: one warning, then off)
        rate = record["evaluations"] / record["seconds"] if record["seconds"] > 0 else None
        bar.update(m.state.generation, record["best_fitness"], rate, m.state.run_best_fitness)

    from cone_mj.evo.trainer import train

    try:
        train(method, pool, plan.generations - done, callback=on_generation)
    except RuntimeError as e:  # a worker died or raised: the last complete generation is kept
        raise RunError(
            f"{error_line(e)}; the run stopped with {method.state.generation} of {plan.generations} "
            "generations done "
            f"(continue it with {stopping.resume_command(run_dir)})"
        ) from e
    finally:
        bar.close()
