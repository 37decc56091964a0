"""Batched numpy controllers: every policy maps an Observation batch to wheel commands.

Interface (duck-typed): `reset(seeds)` with one uint64 noise seed per
simulation, then `act(obs, t) -> (B, n, 2)` wheel commands in [-1, 1] for the
robots of its role (predators or prey).
"""

from cone_mj.control.braitenberg import BraitenbergPrey
from cone_mj.control.heuristic import HeuristicPredator
from cone_mj.control.nets import PredatorNet, PreyNet, sigmoid
from cone_mj.control.prey import load_prey_weights

__all__ = ["BraitenbergPrey", "HeuristicPredator", "PredatorNet", "PreyNet", "load_prey_weights", "sigmoid"]
