"""Captures you can watch: replay a run's best team in its own settings, render it offscreen to an MP4 with
the capture marked (the prey turns green, a counter shows its immobilized iterations) and a PNG of the first
capture."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import numpy as np

from cone_mj.core import checks
from cone_mj.core.layout import CONTROLLER_GENES

CAPTURED_RGBA = (0.1, 0.85, 0.2, 1.0)  # the prey's body and light while it is captured
TRAIL = 20  # iterations of path drawn behind each robot
PANEL = 48  # pixels of the text panel below the arena (a multiple of 16)


@dataclasses.dataclass(frozen=True)
class RunTeam:
    """A run's best team and its Setup (task, evaluator factory) rebuilt from its config.yaml, ready to
    replay."""

    run_dir: Path
    setup: object  # cone_mj.resolve.setup.Setup
    team: np.ndarray  # (n_predators, controller_genes), default 144
    method: str  # config.yaml's method.name (an outside algorithm's own name; its setup is its reference's)

    def evaluator(self, n_epochs: int | None = None, iterations: int | None = None):
        """An Evaluator of the run's task and prey (its own epochs and iterations unless given)."""
        from cone_mj.evaluate.evaluator import Evaluator

        factory = self.setup.factory
        options = dict(factory.overrides)
        if iterations is not None:
            options["iterations"] = checks.integer("--iterations", iterations, 1)
        task = dataclasses.replace(factory, overrides=tuple(sorted(options.items()))).spec()
        return Evaluator(task, n_epochs=n_epochs or factory.n_epochs, prey=factory.prey)

    def default_seed(self) -> int:
        """The evaluation seed of the run's first held-out lifetime (summary.json's test)."""
        from cone_mj.core.seeds import heldout_seeds

        return int(heldout_seeds(self.setup.seed)[0])


def load_best_team(run_dir: str | Path) -> RunTeam:
    """The best team of a run directory (cone_mj.analysis.teams.best_team), checked against the run's task;
    ValueError (one line naming the path) when it is not a run directory or the team does not fit."""
    from cone_mj import rundir
    from cone_mj.analysis.teams import best_team

    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ValueError(f"--team={str(run_dir)!r} is not allowed: no such run directory")
    for name in (rundir.CONFIG, rundir.BEST_TEAM):
        if not (run_dir / name).is_file():
            raise ValueError(
                f"--team={str(run_dir)!r} is not allowed: it is not a cone_mj run directory (no {name})"
            )
    found = best_team(run_dir)
    p, team, path = found.setup, found.team, run_dir / rundir.BEST_TEAM
    expected = (p.task.n_predators, CONTROLLER_GENES)
    if team.shape != expected:
        raise ValueError(
            f"{path}: a team of shape {team.shape} is not allowed: expected {expected} "
            f"({p.task.n_predators} predators of {p.task.name})"
        )
    if not np.isfinite(team).all():
        raise ValueError(f"{path}: a team with non-finite genes is not allowed")
    return RunTeam(run_dir, p, team, found.method)


def replay(best: RunTeam, seeds, epochs: int, iterations: int | None = None, controller=None):
    """Epochs 0..epochs-1 of each evaluation seed (seed-major) with the team, or with `controller` (a policy
    factory: called with the team's PredatorNet); returns (evaluator, traced result)."""
    from cone_mj.control import PredatorNet

    ev = best.evaluator(epochs, iterations)
    seeds = [int(s) for s in seeds]
    net = PredatorNet(np.repeat(best.team[None], len(seeds) * epochs, axis=0))
    policy = net if controller is None else controller(net, ev)
    sims = np.repeat(np.asarray(seeds, np.uint64), epochs)
    res = ev.rollout(policy, sims, np.tile(np.arange(epochs), len(seeds)), trace=True)
    return ev, res


PREDATOR_TRAIL, PREY_TRAIL = (31, 119, 180), (214, 39, 40)  # tab:blue, tab:red


class _Overlay:
    """Draws onto rendered frames: robot trails (numpy) and a text panel below (one matplotlib canvas,
    reused)."""

    def __init__(self, world, size: int):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.world, self.size = world, size
        npred = world.cfg.n_predators
        self.colours = np.array(
            [PREY_TRAIL if r >= npred else PREDATOR_TRAIL for r in range(world.cfg.n_robots)]
        )
        self.fig = Figure(figsize=(size / 100, PANEL / 100), dpi=100, facecolor=(0.1, 0.1, 0.1))
        self.canvas = FigureCanvasAgg(self.fig)
        self.text = self.fig.text(0.02, 0.5, "", va="center", ha="left", fontsize=10, family="monospace")

    def _trails(self, frame: np.ndarray, trails: np.ndarray) -> None:
        """Each robot's path (T, R, 2 metres) as 2-pixel dots every pixel along it."""
        from cone_mj.world.render import to_pixels

        px = to_pixels(self.world, trails, self.size)  # (T, R, 2) column, row
        if len(px) < 2:
            return
        steps = max(int(np.abs(np.diff(px, axis=0)).max()) + 1, 1)
        f = np.linspace(0.0, 1.0, steps, endpoint=False)[:, None, None, None]
        pts = (px[:-1][None] * (1 - f) + px[1:][None] * f).reshape(-1, px.shape[1], 2)  # (N, R, 2)
        for r in range(px.shape[1]):
            c = np.clip(pts[:, r].astype(int), 0, self.size - 2)
            for dc in (0, 1):
                for dr in (0, 1):
                    frame[c[:, 1] + dr, c[:, 0] + dc] = self.colours[r]

    def compose(self, image: np.ndarray, trails: np.ndarray, lines: list[str], captured: bool) -> np.ndarray:
        """The frame (size + PANEL, size, 3) uint8: the image with trails (T, R, 2 metres), the text panel
        below."""
        frame = image.copy()
        self._trails(frame, trails)
        self.text.set_text("\n".join(lines))
        self.text.set_color((0.3, 1.0, 0.4) if captured else "white")
        self.canvas.draw()
        panel = np.asarray(self.canvas.buffer_rgba())[..., :3]
        return np.concatenate([frame, panel], axis=0)


def _prey_geoms(world) -> list[list[int]]:
    """Per prey, the geoms that turn green while it is captured (body and light marker)."""
    names = world.layout.names[world.cfg.n_predators :]
    return [[world.model.geom(f"{n}/{g}").id for g in ("body", "marker")] for n in names]


def frames(ev, res, size: int = 512):
    """Yield (epoch, iteration, frame) for every traced iteration, the capture marked on screen."""
    from cone_mj.world.render import Renderer

    tr = res.trace
    n_iter, n_ep = tr["qpos"].shape[:2]
    geoms = _prey_geoms(ev.world)
    overlay = _Overlay(ev.world, size)
    dt = ev.world.cfg.iteration_time
    with Renderer(ev.world, size) as renderer:
        for e in range(n_ep):
            held = np.cumsum(tr["captured"][:, e], axis=0)  # (T, n_prey) immobilized iterations so far
            for t in range(n_iter):
                now = tr["captured"][t, e]
                colours = {g: CAPTURED_RGBA for j in np.flatnonzero(now) for g in geoms[j]}
                image = renderer.frame(tr["qpos"][t, e], colours)
                lines = [
                    f"epoch {e + 1}/{n_ep}  iteration {t + 1}/{n_iter}  t = {(t + 1) * dt:.1f} s",
                    "prey immobilized: "
                    + ", ".join(f"{int(h)}" for h in held[t])
                    + " iterations"
                    + ("   CAPTURED" if now.any() else ""),
                ]
                trail = tr["pose"][max(0, t - TRAIL) : t + 1, e, :, :2]
                yield e, t, overlay.compose(image, trail, lines, bool(now.any()))


def _tmp(path: Path) -> Path:
    return path.with_name(f".{path.stem}.part{path.suffix}")


def render_capture(
    run_dir: str | Path,
    out: str | Path,
    epochs: int | None = None,
    seed: int | None = None,
    *,
    iterations: int | None = None,
    png: str | Path | None = None,
    size: int = 512,
) -> tuple[Path, Path, dict]:
    """Replay a run's best team to `out` (MP4) and `png` (default: out with .png, the first capture's frame,
    or the last frame when there is none); returns (mp4, png, summary). Files are written whole or not at
    all."""
    import imageio_ffmpeg
    import matplotlib.image as mpimg

    best = load_best_team(run_dir)
    epochs = best.setup.factory.n_epochs if epochs is None else checks.integer("--epochs", epochs, 1)
    seed = best.default_seed() if seed is None else checks.seed("--seed", seed)
    size = checks.integer("size", size, 64, 2048) // 16 * 16  # ffmpeg's macro blocks
    out = Path(out)
    if out.suffix.lower() != ".mp4":
        raise ValueError(f"--video={str(out)!r} is not allowed: it must be an .mp4 file")
    png = out.with_suffix(".png") if png is None else Path(png)
    ev, res = replay(best, [seed], epochs, iterations)
    captured = res.trace["captured"].any(axis=-1)  # (T, E)
    first = np.argwhere(captured.T)  # (epoch, iteration) pairs in time order
    moment = tuple(int(v) for v in first[0]) if len(first) else None
    out.parent.mkdir(parents=True, exist_ok=True)
    png.parent.mkdir(parents=True, exist_ok=True)
    tmp_mp4, tmp_png = _tmp(out), _tmp(png)
    fps = 1.0 / ev.world.cfg.iteration_time  # real time
    n_frames, still = 0, None
    try:
        writer = imageio_ffmpeg.write_frames(
            str(tmp_mp4), (size, size + PANEL), fps=fps, macro_block_size=16, quality=7
        )
        writer.send(None)
        try:
            for e, t, frame in frames(ev, res, size):
                writer.send(np.ascontiguousarray(frame))
                n_frames += 1
                if (e, t) == moment:
                    still = frame
                last = frame
        finally:
            writer.close()
        mpimg.imsave(tmp_png, still if still is not None else last)
        os.replace(tmp_mp4, out)
        os.replace(tmp_png, png)
    except BaseException:
        for p in (tmp_mp4, tmp_png):
            p.unlink(missing_ok=True)
        raise
    summary = {
        "run_dir": str(best.run_dir),
        "task": ev.task.name,
        "seed": seed,
        "epochs": epochs,
        "iterations": ev.task.iterations,
        "frames": n_frames,
        "fps": fps,
        "fitness": float(res.fitness.mean()),
        "captured_iterations": [float(v) for v in res.capture],
        "first_capture": None if moment is None else {"epoch": moment[0], "iteration": moment[1]},
        "video": str(out),
        "png": str(png),
    }
    return out, png, summary
