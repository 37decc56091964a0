"""logger=wandb: a Weights & Biases run, offline (files in <run>/wandb/, `wandb sync` uploads them) unless
logger.wandb_mode=online; resume= continues the same run id; the files go as one artifact."""

from __future__ import annotations

import os
import secrets


class WandbLogger:
    def __init__(self, settings: dict, ctx, saved: dict):
        os.environ.setdefault("WANDB_SILENT", "true")
        import wandb

        self._wandb = wandb
        self.id = saved.get("id") or secrets.token_hex(4)
        self._last = saved.get("step")
        self.run = wandb.init(
            project=settings.get("experiment") or "cone_mj",
            group=ctx.group,
            name=ctx.name,
            id=self.id,
            resume="allow",
            mode=settings.get("wandb_mode") or "offline",
            dir=str(ctx.run_dir),
            config=None if saved else ctx.params,
        )

    def state(self) -> dict:
        return {"id": self.id}

    def last_step(self) -> int | None:  # W&B offline cannot be asked: the step loggers.json last recorded
        return self._last

    def log(self, step: int, values: dict) -> None:
        self.run.log(values, step=step)
        self._last = step

    def finish(self, test: dict, step: int, files: list) -> None:
        self.run.summary.update(test)
        if files:
            artifact = self._wandb.Artifact(f"run-{self.id}", type="run")
            for f in files:
                artifact.add_file(str(f))
            self.run.log_artifact(artifact)

    def close(self, complete: bool) -> None:
        self.run.finish(exit_code=0 if complete else 1)


def open_logger(settings: dict, ctx, saved: dict) -> WandbLogger:
    return WandbLogger(settings, ctx, saved)
