"""logger=tensorboard: event files in <run>/tensorboard/ written with tensorboard's own writer (no
TensorFlow): the config as hparams and text, every numeric metrics.csv cell as a scalar per generation, the
test at the end."""

from __future__ import annotations

import os
import time
from pathlib import Path

DIR = "tensorboard"  # in the run directory: `tensorboard --logdir runs` shows every run


def last_step(logdir: Path, tag: str = "generation") -> int | None:
    """The largest step of `tag` in the event files of `logdir` (read with tensorboard's EventAccumulator)."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    if not logdir.is_dir() or not any(logdir.iterdir()):
        return None
    acc = EventAccumulator(str(logdir), size_guidance={"scalars": 0})
    acc.Reload()
    if tag not in acc.Tags().get("scalars", []):
        return None
    return max(e.step for e in acc.Scalars(tag))


class TensorBoardLogger:
    def __init__(self, ctx):
        from tensorboard.compat.proto.event_pb2 import Event
        from tensorboard.compat.proto.summary_pb2 import Summary
        from tensorboard.summary.writer.event_file_writer import EventFileWriter

        self._event, self._summary = Event, Summary
        self.logdir = Path(ctx.run_dir) / DIR
        self._last = last_step(self.logdir) if ctx.resume else None
        fresh = not (self.logdir.is_dir() and any(self.logdir.iterdir()))
        self.writer = EventFileWriter(str(self.logdir), filename_suffix=f".{os.getpid()}")
        if fresh:
            self._config(ctx.params)

    def _config(self, params: dict) -> None:
        from tensorboard.compat.proto.tensor_pb2 import TensorProto
        from tensorboard.compat.proto.tensor_shape_pb2 import TensorShapeProto
        from tensorboard.plugins.hparams.summary_v2 import hparams_pb
        from tensorboard.plugins.text.metadata import create_summary_metadata

        table = "| key | value |\n|---|---|\n" + "\n".join(f"| {k} | {v} |" for k, v in params.items())
        # 7: DT_STRING
        text = TensorProto(dtype=7, string_val=[table.encode()], tensor_shape=TensorShapeProto())
        config = self._summary.Value(
            tag="config", tensor=text, metadata=create_summary_metadata(display_name="config", description="")
        )
        self.writer.add_event(
            self._event(summary=self._summary(value=[config]), step=0, wall_time=time.time())
        )
        self.writer.add_event(self._event(summary=hparams_pb(params), step=0, wall_time=time.time()))
        self.writer.flush()

    def state(self) -> dict:
        return {"logdir": str(self.logdir)}

    def last_step(self) -> int | None:
        return self._last

    def log(self, step: int, values: dict) -> None:
        summary = self._summary(value=[self._summary.Value(tag=k, simple_value=v) for k, v in values.items()])
        self.writer.add_event(self._event(summary=summary, step=step, wall_time=time.time()))
        self.writer.flush()
        self._last = step

    def finish(
        self, test: dict, step: int, files: list
    ) -> None:  # TensorBoard keeps no files: the test alone
        self.log(step, test)

    def close(self, complete: bool) -> None:
        self.writer.close()


def open_logger(settings: dict, ctx, saved: dict) -> TensorBoardLogger:
    return TensorBoardLogger(ctx)
