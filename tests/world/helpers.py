"""Scripted scenes: a world with robots placed by hand."""

import mujoco
import numpy as np

from cone_mj.world.config import WorldConfig
from cone_mj.world.sim import DataSim
from cone_mj.world.world import World


def scene(poses, n_predators, n_prey, **cfg):
    """World, DataSim and MjData with robots at poses [(x, y, heading), ...] (predators first)."""
    world = World(WorldConfig(n_predators=n_predators, n_prey=n_prey, **cfg))
    data = mujoco.MjData(world.model)
    sim = DataSim(world.model, data)
    world.place(sim, np.asarray(poses, dtype=float)[None])
    return world, sim, data


def drive(world, sim, commands, iterations):
    """Hold wheel commands (R, 2) for some iterations; return poses (T, R, 3)."""
    out = []
    for _ in range(iterations):
        world.command(sim, np.asarray(commands, dtype=float)[None])
        sim.step(world.cfg.n_substeps)
        out.append(world.poses(sim)[0])
    return np.array(out)
