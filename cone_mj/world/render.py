"""Offscreen rendering (EGL by default, chosen at the first render) of world states, with trails over the top
view."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from cone_mj.core.gl import ensure_backend
from cone_mj.world.world import World

# the top camera shows the arena half-side times this margin (see builder._resize_arena)
TOP_MARGIN = 1.08


class Renderer:
    """One offscreen mujoco.Renderer reused across frames (a video), with per-frame geom colours."""

    def __init__(self, world: World, size: int = 768, camera: str = "top"):
        self.world, self.camera = world, camera
        self.data = mujoco.MjData(world.model)
        self.option = mujoco.MjvOption()
        self.option.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False  # no IR rays drawn
        ensure_backend()  # the first render of the process chooses and loads the OpenGL backend
        self._renderer = mujoco.Renderer(world.model, size, size)

    def frame(self, qpos: np.ndarray, colours: dict[int, tuple] | None = None) -> np.ndarray:
        """An RGB image (size, size, 3) at qpos; `colours` maps geom ids to the RGBA they are drawn in."""
        self.data.qpos[:] = qpos
        mujoco.mj_forward(self.world.model, self.data)
        self._renderer.update_scene(self.data, camera=self.camera, scene_option=self.option)
        if colours:
            scene = self._renderer.scene
            for g in scene.geoms[: scene.ngeom]:
                if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and g.objid in colours:
                    g.rgba[:] = colours[g.objid]
        return self._renderer.render().copy()

    def close(self) -> None:
        self._renderer.close()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def render(world: World, qpos: np.ndarray, camera: str = "top", size: int = 768) -> np.ndarray:
    """An RGB image (size, size, 3) of the world at qpos, seen from a named camera."""
    with Renderer(world, size, camera) as renderer:
        return renderer.frame(qpos)


def to_pixels(world: World, xy: np.ndarray, size: int) -> np.ndarray:
    """World x, y (m) to top-camera pixel coordinates (column, row)."""
    half = TOP_MARGIN * world.cfg.arena_side / 2
    col = (xy[..., 0] / half + 1) / 2 * size
    row = (1 - xy[..., 1] / half) / 2 * size
    return np.stack([col, row], axis=-1)


def save_top_view(
    world: World,
    qpos: np.ndarray,
    path: str | Path,
    trails: np.ndarray | None = None,
    title: str | None = None,
    size: int = 768,
) -> Path:
    """A top-down PNG of the final state, with each robot's path (T, R, 2) drawn over it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    image = render(world, qpos, "top", size)
    fig, ax = plt.subplots(figsize=(7, 7), dpi=110)
    ax.imshow(image)
    if trails is not None:
        npred = world.cfg.n_predators
        for r, name in enumerate(world.layout.names):
            px = to_pixels(world, trails[:, r], size)
            colour = "tab:red" if r >= npred else "tab:blue"
            ax.plot(px[:, 0], px[:, 1], color=colour, lw=1.2, alpha=0.8)
            ax.annotate(name, px[-1], color="black", fontsize=7, xytext=(4, 4), textcoords="offset points")
    ax.set_axis_off()
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path)
    plt.close(fig)
    return path
