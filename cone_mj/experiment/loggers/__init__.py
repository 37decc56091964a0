"""Loggers that mirror a run's files (SPEC §12: metrics.csv and summary.json stay the source of truth).

`logger=csv` (the default) is the run directory alone; `logger=tensorboard`, `mlflow`, `wandb`, or several as
`logger=[tensorboard,mlflow]`, each get the resolved config, every numeric metrics.csv cell (step =
generation), the held-out test and the files. A logger that is missing or fails costs one warning line, never
the run.
"""

from cone_mj.experiment.loggers.hub import LOGGERS, Loggers, check, start

__all__ = ["LOGGERS", "Loggers", "check", "start"]
