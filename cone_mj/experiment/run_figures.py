"""The figures a run ends with (render=true): curves.png from metrics.csv, and capture.mp4 and capture.png of
the best team on a held-out lifetime. Drawn after summary.json is complete: a drawing that fails costs one
warning line, never the run."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from cone_mj import rundir
from cone_mj.core import messages
from cone_mj.core.checks import error_line

RENDER_SIZE = 512  # pixels of the video's arena (a quick run's 2 x 150 frames: about 16 s on 2 busy cores)
RENDER_FRAMES = (
    600  # at most this many frames (whole epochs, at least one): lab films its whole lifetime, paper 1 epoch
)


def warn(what: str, error: BaseException) -> None:
    """The one line a figure that could not be drawn costs (the run itself is complete)."""
    from cone_mj.core.gl import is_gl_error, render_error

    reason = error_line(render_error(error) if is_gl_error(error) else error)
    messages.warning(f"{what}: {reason}; the run is complete (render=false skips it)")


def render(plan, run_dir: Path, summary: dict, heldout: np.ndarray) -> dict:
    """Draw curves.png from metrics.csv, and film the best team on the first held-out lifetime in which it
    captures (else the first one) to capture.mp4 and capture.png (its first epochs, at most RENDER_FRAMES
    frames; `heldout`: the held-out lifetimes' evaluation seeds); each independently, a failure one warning
    line on stderr. Returns summary.json's `render` entry (a file that was not drawn is null; lifetime, epoch
    and iteration count from 0)."""
    started = time.perf_counter()
    n_epochs, iterations = plan.factory.n_epochs, plan.task.iterations
    epochs = min(n_epochs, max(1, RENDER_FRAMES // iterations))
    out = {
        "curves": None,
        "video": None,
        "png": None,
        "lifetime": None,
        "seed": None,
        "epochs": epochs,
        "of_epochs": n_epochs,
        "captures": None,
        "first_capture": None,
        "frames": None,
        "size": RENDER_SIZE,
        "seconds": None,
    }
    try:
        from cone_mj.analysis.run_curves import run_curves

        # a finished run resumed: none of an earlier finish stays
        (run_dir / rundir.CURVES).unlink(missing_ok=True)
        tmp = run_dir / f".{Path(rundir.CURVES).stem}.part.png"
        try:
            run_curves(
                run_dir / rundir.METRICS,
                tmp,
                f"{summary['method']} on {summary['task']}, protocol "
                f"{summary['protocol']}, {summary['prey']} prey, seed {summary['seed']}",
            )
            os.replace(tmp, run_dir / rundir.CURVES)
        finally:
            tmp.unlink(missing_ok=True)
        out["curves"] = rundir.CURVES
    except Exception as e:
        warn(f"{rundir.CURVES} not drawn", e)
    test = summary.get("test")
    try:
        if test is None:
            raise ValueError("the run has no best team")
        from cone_mj.analysis.video import render_capture

        for name in (rundir.VIDEO, rundir.STILL):
            (run_dir / name).unlink(missing_ok=True)
        per = test["capture_per_lifetime"]
        lifetime = next((i for i, c in enumerate(per) if c > 0), 0)
        seed = int(heldout[lifetime])
        _, _, video = render_capture(
            run_dir,
            run_dir / rundir.VIDEO,
            epochs=epochs,
            seed=seed,
            png=run_dir / rundir.STILL,
            size=RENDER_SIZE,
        )
        out.update(
            video=rundir.VIDEO,
            png=rundir.STILL,
            lifetime=lifetime,
            seed=seed,
            captures=video["first_capture"] is not None,
            first_capture=video["first_capture"],
            frames=video["frames"],
        )
    except Exception as e:
        warn("capture video not rendered", e)
    out["seconds"] = time.perf_counter() - started
    return out


def figures_line(summary: dict, lifetimes: int) -> str | None:
    """The final line naming the figures drawn (None when none was); `lifetimes`: the held-out test's size."""
    test = summary.get("test")
    shown = summary.get("render")
    if shown and (shown["curves"] or shown["video"]):
        made = [shown["curves"]] if shown["curves"] else []
        if shown["video"]:  # counted from 1 here, as on the video's screen (summary.json counts from 0)
            fc, n = shown["first_capture"], (test or {}).get("lifetimes", lifetimes)
            moment = (
                f"first capture at epoch {fc['epoch'] + 1} iteration {fc['iteration'] + 1}"
                if fc is not None
                else "no capture in it"
            )
            if fc is None and test is not None and test["lifetimes_with_capture"] == 0:
                moment += f": the best team captures in none of the {n}"
            part = (
                f", its first {shown['epochs']} of {shown['of_epochs']} epochs"
                if shown.get("epochs", 0) < shown.get("of_epochs", 0)
                else ""
            )
            made += [
                f"{shown['video']} (held-out lifetime {shown['lifetime'] + 1} of {n}{part}, {moment})",
                shown["png"],
            ]
        return f"figures: {', '.join(made)} in {summary['run_dir']}"
    return None
