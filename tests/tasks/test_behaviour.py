"""The behaviour labellers' rules, their threshold checks, and the switch counter behind S = A/N."""

import numpy as np
import pytest

from cone_mj.core.checks import CheckError
from cone_mj.tasks.behaviour import (
    LABELLERS,
    LABELS,
    SENSORY_LABELS,
    DefaultLabeller,
    MotorLabeller,
    SensoryLabeller,
    SwitchCounter,
    make_labeller,
)

IDLE, FORWARD, ARC, SPIN, REVERSE = range(5)
S_IDLE, S_SEARCH, S_PURSUE, S_ORBIT, S_POSITION = range(5)


def _light(sensor=None, n=1):
    light = np.zeros((1, n, 8))
    if sensor is not None:
        light[0, :, sensor] = 0.5
    return light


def _labels(labeller, cmds, light=None):
    """Labels of a sequence of commands of one predator, one iteration each."""
    cmd = np.array(cmds, float)[None]  # (1, n, 2): n commands side by side
    return labeller.classify(cmd, _light(n=len(cmds)) if light is None else light)[0].tolist()


def test_default_is_the_motor_labeller_with_idle_first():
    assert DefaultLabeller is MotorLabeller and LABELS[0] == "idle" and SENSORY_LABELS[0] == "idle"
    assert MotorLabeller.labels == LABELS


def test_labellers_is_the_one_list_of_labellers_and_the_default_is_its_first():
    assert next(iter(LABELLERS.values())) is DefaultLabeller
    assert type(make_labeller()) is DefaultLabeller and type(make_labeller("sensory")) is SensoryLabeller
    mine = SensoryLabeller(turn=0.5)
    assert make_labeller(mine) is mine
    with pytest.raises(ValueError, match=r"^labeller='roles' is not allowed: choose one of motor, sensory$"):
        make_labeller("roles")
    with pytest.raises(ValueError, match=r"a labeller needs labels and classify"):
        make_labeller(object())


def test_the_evaluator_takes_a_labeller_by_name():
    from cone_mj.core.layout import CONTROLLER_GENES
    from cone_mj.evaluate.evaluator import Evaluator
    from cone_mj.tasks.registry import get_task

    task = get_task("pursuit", team_type=1, iterations=5, arena_side=1.0)
    res = Evaluator(task, n_epochs=1, prey="braitenberg", labeller="sensory").evaluate(
        np.zeros((1, task.n_predators, CONTROLLER_GENES)), np.array([0], np.uint64)
    )
    assert res.labels == SENSORY_LABELS and res.label_counts.sum() == 5 * task.n_predators


def test_motor_rules():
    cases = [
        ([0.05, -0.05], IDLE),
        ([0.0, 0.0], IDLE),
        ([1.0, 1.0], FORWARD),
        ([0.9, 0.6], FORWARD),  # w / v = 0.2 <= 0.25
        ([1.0, 0.5], ARC),  # w / v = 0.33
        ([0.2, 1.0], ARC),  # curving the other way
        ([1.0, -1.0], SPIN),
        ([0.0, 0.6], SPIN),  # pivot on the stopped wheel
        ([-0.3, 0.8], SPIN),
        ([-1.0, -1.0], REVERSE),
        ([-1.0, -0.4], REVERSE),  # reversing on an arc
    ]
    got = _labels(MotorLabeller(), [c for c, _ in cases])
    for (cmd, want), label in zip(cases, got, strict=True):
        assert label == want, (cmd, LABELS[label], LABELS[want])


def test_motor_labels_ignore_what_is_sensed():
    lab, cmds = MotorLabeller(), [[1.0, 0.2], [0.5, 0.5], [-0.5, 0.5]]
    assert _labels(lab, cmds, _light(2, n=3)) == _labels(lab, cmds, _light(6, n=3)) == _labels(lab, cmds)


def test_thresholds_move_the_boundaries():
    assert _labels(MotorLabeller(arc=0.5), [[1.0, 0.5]]) == [FORWARD]
    assert _labels(MotorLabeller(idle=0.3), [[0.25, 0.2]]) == [IDLE]


def test_sensory_rules():
    lab = SensoryLabeller()
    cases = [
        ([0.05, -0.05], 2, S_IDLE),  # still, even with the prey in front
        ([1.0, 1.0], None, S_SEARCH),
        ([1.0, 0.8], 2, S_PURSUE),  # prey dead ahead
        ([1.0, 0.8], 1, S_PURSUE),  # +45 degrees
        ([1.0, -0.5], 2, S_ORBIT),  # turning hard around a sensed prey
        ([1.0, 1.0], 6, S_POSITION),  # prey behind
    ]
    for cmd, sensor, label in cases:
        got = lab.classify(np.array([[cmd]], float), _light(sensor))[0, 0]
        assert got == label, (cmd, sensor, SENSORY_LABELS[got], SENSORY_LABELS[label])


@pytest.mark.parametrize(
    "make, name, value, allowed",
    [
        (MotorLabeller, "idle", 0.0, "(0, 1)"),
        (MotorLabeller, "idle", 1.0, "(0, 1)"),
        (MotorLabeller, "arc", 1.5, "(0, 1)"),
        (MotorLabeller, "arc", float("nan"), "(0, 1)"),
        (MotorLabeller, "arc", "0.3", "(0, 1)"),
        (SensoryLabeller, "turn", 2.5, "(0, 2]"),
        (SensoryLabeller, "idle", -0.1, "(0, 1)"),
    ],
)
def test_threshold_outside_its_range_is_one_line_naming_value_and_range(make, name, value, allowed):
    with pytest.raises(CheckError) as err:
        make(**{name: value})
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"{name}={value!r} is not allowed") and allowed in text


def _s(labels_over_time):
    """S = A / N of one predator's label sequence through the switch counter."""
    c = SwitchCounter((1, 1), len(LABELS))
    for label in labels_over_time:
        c.update(np.array([[label]]))
    return c.switches[0, 0] / c.possible[0, 0], c.counts[0, 0]


def test_s_of_a_scripted_switcher_and_a_constant_controller():
    lab = MotorLabeller()
    t = np.arange(41)
    constant = np.tile([0.8, 0.7], (len(t), 1))
    switcher = np.where((t % 2 == 0)[:, None], [1.0, 1.0], [1.0, -1.0])  # straight, spin, straight, ...
    slow = np.where((t // 10 % 2 == 0)[:, None], [1.0, 1.0], [0.0, 0.0])  # 10 forward, 10 stopped, ...
    s_const, counts = _s(lab.classify(constant[:, None, None], None)[:, 0, 0])
    assert s_const == 0 and counts[FORWARD] == len(t)
    s_switch, counts = _s(lab.classify(switcher[:, None, None], None)[:, 0, 0])
    assert s_switch == 1 and counts[FORWARD] == 21 and counts[SPIN] == 20
    s_slow, _ = _s(lab.classify(slow[:, None, None], None)[:, 0, 0])
    assert s_slow == pytest.approx(4 / 40)


def test_switch_counter_counts_changes_within_epochs():
    c = SwitchCounter((2, 1), len(LABELS))
    seq = [[1, 1], [1, 2], [2, 2], [1, 2]]  # sim 0: 1,1,2,1 (A=2); sim 1: 1,2,2,2 (A=1)
    for row in seq:
        c.update(np.array(row)[:, None])
    assert c.switches[:, 0].tolist() == [2, 1]
    assert c.possible[:, 0].tolist() == [3, 3]
    assert c.counts[0, 0].tolist() == [0, 3, 1, 0, 0]


def test_ended_epochs_stop_counting():
    c = SwitchCounter((2, 1), len(LABELS))
    c.update(np.array([[1], [1]]))
    c.update(np.array([[2], [2]]), active=np.array([True, False]))
    assert c.switches[:, 0].tolist() == [1, 0] and c.possible[:, 0].tolist() == [1, 0]
    assert c.counts[1, 0].sum() == 1


class _Scripted:
    """A batched predator policy: predator 0 alternates straight and spin, the others drive straight."""

    def __init__(self, n_sims, n_pred):
        self.shape = (n_sims, n_pred, 2)

    def reset(self, seeds=None):
        pass

    def act(self, obs, t):
        cmd = np.full(self.shape, 0.8)
        cmd[:, 0, 1] = 0.8 if t % 2 == 0 else -0.8
        return cmd


def test_rollout_counts_switches_of_a_scripted_switcher_and_constant_drivers():
    from cone_mj.evaluate.evaluator import Evaluator
    from cone_mj.tasks import get_task

    ev = Evaluator(get_task("pursuit", team_type=2, iterations=30), n_epochs=1, prey="braitenberg")
    out = ev.rollout(_Scripted(2, 3), np.arange(2, dtype=np.uint64), np.zeros(2, int))
    assert out.possible.tolist() == [[29] * 3] * 2
    assert out.switches.tolist() == [[29, 0, 0]] * 2
    assert out.label_counts[:, 0, [FORWARD, SPIN]].tolist() == [[15, 15]] * 2
    assert out.label_counts[:, 1:, FORWARD].tolist() == [[30, 30]] * 2
