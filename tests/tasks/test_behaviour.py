"""The default behaviour labeller's rules and the switch counter behind S = A/N."""

import numpy as np

from cone_mj.tasks.behaviour import LABELS, DefaultLabeller, SwitchCounter

IDLE, SEARCH, PURSUE, ORBIT, POSITION = range(5)


def _light(sensor=None):
    light = np.zeros((1, 1, 8))
    if sensor is not None:
        light[0, 0, sensor] = 0.5
    return light


def test_rules():
    lab = DefaultLabeller()
    cases = [
        ([0.05, -0.05], 2, IDLE),  # still, even with the prey in front
        ([1.0, 1.0], None, SEARCH),
        ([1.0, 0.8], 2, PURSUE),  # prey dead ahead
        ([1.0, 0.8], 1, PURSUE),  # +45 degrees
        ([1.0, -0.5], 2, ORBIT),  # turning hard around a sensed prey
        ([1.0, 1.0], 6, POSITION),  # prey behind
    ]
    for cmd, sensor, label in cases:
        got = lab.classify(np.array([[cmd]], float), _light(sensor))[0, 0]
        assert got == label, (cmd, sensor, LABELS[got], LABELS[label])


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
