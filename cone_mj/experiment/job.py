"""Hydra's task function: one planned run in Hydra's output directory.

The ValidateJobs callback plans a job before Hydra creates its directory and hands the Plan over in
`on_job_start` (a `Ticket`), so a job is planned once; only a job whose values a sweeper chose as it went
(optuna's intervals) is planned here, and when it is refused its directory is removed again.
"""

from __future__ import annotations

import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

from cone_mj import rundir
from cone_mj.core.checks import error_line
from cone_mj.experiment import resuming, stopping, sweeps
from cone_mj.experiment.errors import PROG, report
from cone_mj.experiment.plan import ConfigError, Plan, plan
from cone_mj.rundir.files import MULTIRUN


def plan_job(config) -> Plan:
    """Plan one job; any failure is a ConfigError (one line), never an exception Hydra would only warn
    about."""
    try:
        return plan(config)
    except ConfigError:
        raise
    except Exception as e:  # e.g. a registry entry the planner does not know how to read
        raise ConfigError(f"this job cannot be planned: {type(e).__name__}: {error_line(e)}") from e


@dataclass
class Ticket:
    """What the callback hands a job: its Plan (None: plan it now), the sweep directory it reserved and the
    parents it created, all removed again when no run starts in them."""

    plan: Plan | None = None
    sweep: Path | None = None
    created: tuple[Path, ...] = ()

    def clean(self, run_dir: Path) -> None:
        rundir.remove_if_empty_run(run_dir)
        sweep = self.sweep
        if (
            sweep is not None
            and sweep.is_dir()
            and {q.name for q in sweep.iterdir()} <= {MULTIRUN, rundir.LOCK}
        ):
            shutil.rmtree(sweep)
        rundir.remove_empty(list(self.created))


class Job:
    """The task function (a callable, so the callback can hand it the job's Ticket); returns the run's best
    fitness (for sweepers). In a sweep, a job whose directory holds a run continues it (the callback admits
    only a fresh sweep directory or the same sweep again) or, when complete, is skipped."""

    def __init__(self) -> None:
        self.ticket: Ticket | None = None

    def __call__(self, cfg) -> float:
        from hydra.core.hydra_config import HydraConfig

        from cone_mj.experiment.run import RunBusy, RunError, run_experiment
        from cone_mj.experiment.summary import format_summary

        hc = HydraConfig.get()
        run_dir = Path(hc.runtime.output_dir)
        ticket, self.ticket = self.ticket or Ticket(), None
        sweep = str(hc.mode) == "RunMode.MULTIRUN"
        if sweep:
            print(f"{PROG}: job {hc.job.num}: {' '.join(hc.overrides.task)}", flush=True)
        resume = sweep and rundir.holds_run(run_dir)
        try:
            p = ticket.plan if ticket.plan is not None else plan_job(cfg)
            if rundir.holds_run(run_dir) and not sweep:
                raise ConfigError(
                    f"run directory {run_dir} already holds a run; continue it with "
                    f"{stopping.resume_command(run_dir)}"
                )
            done = sweeps.job_done(run_dir, p.render) if resume else None
            if done is not None:
                print(f"{PROG}: job {hc.job.num}: complete, skipped ({run_dir})", flush=True)
                return float(done["best_fitness"] if done.get("best_fitness") is not None else "nan")
            if resume:
                resuming.check_versions(run_dir, False)
        except ConfigError as e:
            ticket.clean(run_dir)
            raise SystemExit(report(str(e))) from None
        except ValueError as e:  # a job directory the continued sweep cannot resume: kept as it is
            raise SystemExit(report(str(e))) from None
        try:
            summary = run_experiment(p, run_dir, resume=resume)
        except RunBusy as e:  # another process runs this directory: nothing of it is touched
            raise SystemExit(report(str(e), 1)) from None
        except RunError as e:
            if not resume:
                ticket.clean(run_dir)
            raise SystemExit(report(str(e), 1)) from None
        except (
            ValueError
        ) as e:  # a damaged or foreign run in a continued sweep's job directory: kept as it is
            raise SystemExit(report(str(e))) from None
        except KeyboardInterrupt as e:
            raise stopping.Stopped(_stopped(e, run_dir, hc, ticket)) from None
        print(format_summary(summary), flush=True)
        return float(summary["best_fitness"])


def _stopped(e: KeyboardInterrupt, run_dir: Path, hc, ticket: Ticket) -> int:
    """Print how an interrupted job continues (its sweep, or its run) and return the exit code; a run that
    wrote nothing yet leaves no directory."""
    if str(hc.mode) == "RunMode.MULTIRUN":
        line = stopping.continue_line(e, hc.sweep.dir)
    elif rundir.holds_run(run_dir):
        line = stopping.continue_line(e, run_dir)
    else:
        ticket.clean(run_dir)
        line = stopping.unstarted_line(e)
    print("\n" + line, file=sys.stderr)
    return stopping.code(e)
