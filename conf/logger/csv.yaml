# logger=csv (the default): metrics.csv and summary.json only, the run directory's own files (docs/experiments.md).
# Other loggers mirror them; csv is always written: logger=[csv,tensorboard] equals logger=tensorboard.
