"""The act kernel's policy arguments: which predator policy, prey and labeller it runs, their parameters and
constant arrays (uploaded once per device loop), and the prey genotypes a batch of batched prey nets uploads.
"""

from __future__ import annotations

import numpy as np

from cone_mj.control import HeuristicPredator, PredatorNet
from cone_mj.control.braitenberg import BraitenbergPrey
from cone_mj.control.nets import PreyNet
from cone_mj.core.layout import N_IR, PREY_HIDDEN, PREY_NEURON_GENES
from cone_mj.core.sensor_layout import IR_ANGLES_DEG, LIGHT_ANGLES_DEG
from cone_mj.evaluate.warp_import import import_warp
from cone_mj.evaluate.warp_kernels import kernels as K
from cone_mj.evaluate.warp_kernels import policies as P
from cone_mj.tasks.behaviour import MotorLabeller, SensoryLabeller

wp, _ = import_warp()
PREDATORS = {PredatorNet: P.PRED_NET, HeuristicPredator: P.PRED_HEURISTIC}
LABELLERS = {MotorLabeller: P.LABEL_MOTOR, SensoryLabeller: P.LABEL_SENSORY}


def supported(predators, prey, labeller) -> bool:
    """Whether act has device functions for these predators, prey and labeller (an object each)."""
    return (
        type(predators) in PREDATORS
        and (isinstance(prey, PreyNet) or type(prey) is BraitenbergPrey)
        and type(labeller) in LABELLERS
    )


def pack_prey(prey: PreyNet) -> np.ndarray:
    """(nets, PREY_HIDDEN, PREY_NEURON_GENES) float32: each hidden neuron's N_IR input weights, then its 2
    output weights (PreyNet.from_genomes' layout); one net (shared) or one a world (batched)."""
    w_hidden = prey.w_hidden.reshape(-1, PREY_HIDDEN, N_IR)
    w_out = prey.w_out.reshape(-1, 2, PREY_HIDDEN)
    return np.concatenate([w_hidden, np.swapaxes(w_out, -1, -2)], axis=-1).astype(np.float32)


def batched(prey) -> bool:
    """A PreyNet with one net a world (prey evolution's case): its weights are uploaded with each batch."""
    return isinstance(prey, PreyNet) and prey.w_hidden.ndim == 3


def _mask(angles_deg) -> np.ndarray:
    """1 where a sensor lies within +-45 deg of the heading (the host classes' front sensors), else 0."""
    return (np.abs(np.asarray(angles_deg)) <= 45.0).astype(np.int32)


class PolicyArgs:
    """The policy arguments of act for one prey and labeller (on `device`); predator_args for a batch's
    predators."""

    def __init__(self, prey, labeller, device):
        self.prey_kind = K.PREY_NET if isinstance(prey, PreyNet) else K.PREY_BRAITENBERG
        self.prey_batched = int(batched(prey))
        brait = prey if isinstance(prey, BraitenbergPrey) else BraitenbergPrey()
        shared = pack_prey(prey) if isinstance(prey, PreyNet) and not self.prey_batched else None
        arrays = {
            "ir_angles": (np.radians(IR_ANGLES_DEG), np.float32),
            "ir_front": (_mask(IR_ANGLES_DEG), np.int32),
            "light_front": (_mask(LIGHT_ANGLES_DEG), np.int32),
            "prey_weights": (
                np.zeros((1, PREY_HIDDEN, PREY_NEURON_GENES)) if shared is None else shared,
                None,
            ),
            "brait": (np.stack([brait._left, brait._right, brait._rear]), np.float32),
        }
        with wp.ScopedDevice(device):
            self.const = {
                k: wp.array(np.ascontiguousarray(v, dtype=t or np.float32)) for k, (v, t) in arrays.items()
            }
        self.brait_args = (self.const["brait"], brait._front[0], brait._front[1], brait.jitter)
        kind = LABELLERS[type(labeller)]
        param = labeller.arc if kind == P.LABEL_MOTOR else labeller.turn
        self.label_args = (kind, labeller.idle, param, self.const["light_front"])

    def prey_weights(self, bufs):
        """The prey nets act reads: the shared constant, or the batch's uploaded array."""
        return bufs.prey_weights if self.prey_batched else self.const["prey_weights"]

    def predator_args(self, predators) -> tuple:
        """(kind, the heuristic's sensor range, wall threshold and arrival distance, IR angles, front IR)."""
        kind = PREDATORS[type(predators)]
        h = predators if kind == P.PRED_HEURISTIC else HeuristicPredator()
        c = self.const
        return (kind, h.sensor_range, h.wall_threshold, h.arrive, c["ir_angles"], c["ir_front"])
