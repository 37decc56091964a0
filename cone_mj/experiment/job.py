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
from cone_mj.experiment import stopping
from cone_mj.experiment.errors import PROG, report
from cone_mj.experiment.plan import ConfigError, Plan, plan


def plan_job(config) -> Plan:
    """Plan one job; any failure is a ConfigError (one line), never an exception Hydra would only warn about."""
    try:
        return plan(config)
    except ConfigError:
        raise
    except Exception as e:  # e.g. a registry entry the planner does not know how to read
        raise ConfigError(f"this job cannot be planned: {type(e).__name__}: {error_line(e)}") from e


@dataclass
class Ticket:
    """What the callback hands a job: its Plan (None: plan it now), the sweep directory it reserved and the parents
    it created, all removed again when no run starts in them."""

    plan: Plan | None = None
    sweep: Path | None = None
    created: tuple[Path, ...] = ()

    def clean(self, run_dir: Path) -> None:
        rundir.remove_if_empty_run(run_dir)
        if self.sweep is not None and self.sweep.is_dir() and {q.name for q in self.sweep.iterdir()} <= {"multirun.yaml"}:
            shutil.rmtree(self.sweep)
        rundir.remove_empty(list(self.created))


class Job:
    """The task function (a callable, so the callback can hand it the job's Ticket); returns the run's best fitness
    (for sweepers)."""

    def __init__(self) -> None:
        self.ticket: Ticket | None = None

    def __call__(self, cfg) -> float:
        from hydra.core.hydra_config import HydraConfig

        from cone_mj.experiment.run import RunError, run_experiment
        from cone_mj.experiment.summary import format_summary

        hc = HydraConfig.get()
        run_dir = Path(hc.runtime.output_dir)
        ticket, self.ticket = self.ticket or Ticket(), None
        if str(hc.mode) == "RunMode.MULTIRUN":
            print(f"{PROG}: job {hc.job.num}: {' '.join(hc.overrides.task)}", flush=True)
        try:
            p = ticket.plan if ticket.plan is not None else plan_job(cfg)
            if rundir.holds_run(run_dir):
                raise ConfigError(f"run directory {run_dir} already holds a run; continue it with resume={run_dir}")
        except ConfigError as e:
            ticket.clean(run_dir)
            raise SystemExit(report(str(e))) from None
        try:
            summary = run_experiment(p, run_dir)
        except RunError as e:
            ticket.clean(run_dir)
            raise SystemExit(report(str(e), 1)) from None
        except KeyboardInterrupt as e:
            print(f"\n{PROG}: {stopping.word(e)}; continue with: {PROG} resume={run_dir}", file=sys.stderr)
            raise SystemExit(getattr(e, "code", 130)) from None
        print(format_summary(summary), flush=True)
        return float(summary["best_fitness"])
