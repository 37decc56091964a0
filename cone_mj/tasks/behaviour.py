"""Behaviour labels of a predator's iteration and the switch counts behind S = A/N.

The classifier is pluggable: anything with `labels` (names, `idle` first) and
`classify(cmd, light) -> (B, n) int` can replace DefaultLabeller, and LABELLERS
names the shipped ones (the default first; a new labeller is a row there). The
default (MotorLabeller) names the motor pattern a predator's two wheel commands
make, the paper's "distinct motor outputs (actions)" (Sect. 2.2); SensoryLabeller,
the rules before issue 9, is kept for comparison (docs/behaviour.md).
"""

from __future__ import annotations

import numpy as np

from cone_mj.core import checks
from cone_mj.core.sensor_layout import LIGHT_ANGLES_DEG

LABELS = ("idle", "forward", "arc", "spin", "reverse")
SENSORY_LABELS = ("idle", "search", "pursue", "orbit", "position")
_IDLE, _FORWARD, _ARC, _SPIN, _REVERSE = range(len(LABELS))
_FRONT_LIGHT = np.flatnonzero(np.abs(np.array(LIGHT_ANGLES_DEG)) <= 45.0)  # within +-45 deg (shipped: 1-3)


def drive(cmd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Forward speed v = (left + right) / 2 and turn rate w = (left - right) / 2 of wheel commands (...,
    2)."""
    cmd = np.asarray(cmd, dtype=np.float64)
    return (cmd[..., 0] + cmd[..., 1]) / 2, (cmd[..., 0] - cmd[..., 1]) / 2


def _still(cmd: np.ndarray, idle: float) -> np.ndarray:
    """Both wheel commands below `idle` of top speed in magnitude."""
    return np.all(np.abs(cmd) < idle, axis=-1)


def _checked_idle(idle: float) -> float:
    """Both labellers' idle threshold: a fraction of top speed in (0, 1) below which the wheels are still."""
    return checks.real(
        "idle",
        idle,
        0.0,
        1.0,
        open_low=True,
        open_high=True,
        what="fraction of top speed below which both wheels count as stopped",
    )


class MotorLabeller:
    """The motor pattern of each predator's wheel commands, (B, n) indices into LABELS.

    With v the forward speed and w the turn rate (fractions of top speed):
    idle: both wheels below `idle`; spin: |w| >= |v| and w != 0, turning on the
    spot (wheels opposed or one stopped); reverse: v < 0, not spinning;
    arc: v > 0 and |w| > `arc` x v, curving forward (the paper's knocker's
    semi-circles); forward: v >= 0 and |w| <= `arc` x v, nearly straight
    (pursuing, blocking). What the predator senses does not enter.
    """

    labels = LABELS

    def __init__(self, idle: float = 0.1, arc: float = 0.25):
        self.idle = _checked_idle(idle)
        self.arc = checks.real(
            "arc",
            arc,
            0.0,
            1.0,
            open_low=True,
            open_high=True,
            what="turn rate / forward speed above which forward motion is an arc",
        )

    def classify(self, cmd: np.ndarray, light: np.ndarray | None = None) -> np.ndarray:
        """Labels of commands (B, n, 2); `light` is accepted for the pluggable signature and not used."""
        v, w = drive(cmd)
        turn, speed = np.abs(w), np.abs(v)
        out = np.full(v.shape, _FORWARD, dtype=np.int8)
        # Later rules override earlier ones; copyto(where=) is boolean assignment without the index building.
        np.copyto(out, _ARC, where=(v > 0) & (turn > self.arc * v))
        np.copyto(out, _REVERSE, where=v < 0)
        np.copyto(out, _SPIN, where=(turn >= speed) & (turn > 0))
        np.copyto(out, _IDLE, where=_still(cmd, self.idle))
        return out


class SensoryLabeller:
    """The rules before issue 9, from the wheel commands and light sensors (SENSORY_LABELS).

    idle: both wheel commands below `idle` of top speed; search: moving, no prey
    sensed; orbit: prey sensed and turning hard (|left - right| > `turn`); pursue:
    prey sensed within +-45 deg of the heading; position: prey sensed, other motion.
    """

    labels = SENSORY_LABELS

    def __init__(self, idle: float = 0.1, turn: float = 1.0):
        self.idle = _checked_idle(idle)
        self.turn = checks.real(
            "turn",
            turn,
            0.0,
            2.0,
            open_low=True,
            what="|left - right| above which a predator sensing the prey orbits",
        )

    def classify(self, cmd: np.ndarray, light: np.ndarray) -> np.ndarray:
        """Labels of commands (B, n, 2) given the light readings (B, n, N_LIGHT) the predator decided on."""
        sensed = light.max(axis=-1) > 0
        in_front = np.isin(np.argmax(light, axis=-1), _FRONT_LIGHT)
        hard_turn = np.abs(cmd[..., 0] - cmd[..., 1]) > self.turn
        out = np.full(cmd.shape[:-1], 4, dtype=np.int8)  # position
        out[sensed & in_front] = 2  # pursue
        out[sensed & hard_turn] = 3  # orbit
        out[~sensed] = 1  # search
        out[_still(cmd, self.idle)] = 0
        return out


LABELLERS = {"motor": MotorLabeller, "sensory": SensoryLabeller}  # the labeller registry; the default first
DefaultLabeller = next(iter(LABELLERS.values()))


def make_labeller(labeller=None):
    """A labeller from a name in LABELLERS (None: the default) or a labeller object."""
    if labeller is None:
        return DefaultLabeller()
    if isinstance(labeller, str):
        if labeller not in LABELLERS:
            raise ValueError(f"labeller={labeller!r} is not allowed: choose one of {', '.join(LABELLERS)}")
        return LABELLERS[labeller]()
    if not hasattr(labeller, "labels") or not hasattr(labeller, "classify"):
        raise ValueError(
            f"labeller={labeller!r} is not allowed: a labeller needs labels and classify(cmd, light)"
        )
    return labeller


class SwitchCounter:
    """Accumulates, per (simulation, predator), label changes A, possible changes N and label counts."""

    def __init__(self, shape: tuple[int, int], n_labels: int):
        self.switches = np.zeros(shape, dtype=np.int64)
        self.possible = np.zeros(shape, dtype=np.int64)
        self.counts = np.zeros(shape + (n_labels,), dtype=np.int64)
        self._prev = None
        self._rows = np.arange(shape[0])[:, None]
        self._cols = np.arange(shape[1])[None, :]

    def update(self, labels: np.ndarray, active: np.ndarray | None = None) -> None:
        """Add one iteration; `active` (B,) masks simulations whose epoch has ended."""
        inc = 1 if active is None else active[:, None].astype(np.int64)  # every epoch live: no mask
        self.counts[self._rows, self._cols, labels] += inc  # each (sim, predator) once: no repeats
        if self._prev is not None:
            changed = labels != self._prev
            self.switches += changed if active is None else changed * inc
            self.possible += inc
        self._prev = labels
