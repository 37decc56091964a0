"""The read side of run directories: results (load_runs, best_team), stats (Sect. 4.5), figures, report
(cone-mj-report); docs/experiments.md describes the frames and the report."""
