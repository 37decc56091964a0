"""The lesion switch: the heuristic drives a predator exactly while (and, with hold, shortly after) its
flanker or knocker behaviour is detected; lesion_table's frame on a smoke run."""

import numpy as np
import pytest

from cone_mj.analysis.lesion import LesionedTeam, lesion_table
from cone_mj.analysis.roles import ROLES, RoleLabeller


class Constant:
    """A scripted policy: the same wheel commands for every predator, recording what it returned."""

    def __init__(self, cmd, n=3):
        self.cmd, self.n, self.out = np.asarray(cmd, float), n, []

    def reset(self, seeds):
        self.b, self.out = len(seeds), []

    def act(self, obs, t):
        self.out.append(np.broadcast_to(self.cmd, (self.b, self.n, 2)).copy())
        return self.out[-1]


class Recorder:
    """Wraps a policy and keeps each command it gave."""

    def __init__(self, policy):
        self.policy, self.out = policy, []

    def reset(self, seeds):
        self.policy.reset(seeds)
        self.out = []

    def act(self, obs, t):
        self.out.append(self.policy.act(obs, t).copy())
        return self.out[-1]


class Scripted:
    """A labeller that names roles from a schedule (T, B, n) of role names."""

    labels = ROLES

    def __init__(self, schedule):
        self.schedule, self.t = schedule, 0

    def classify_obs(self, obs):
        self.t += 1
        return np.vectorize(ROLES.index)(self.schedule[self.t - 1])


# (T=5, B=1, n=2)
SCHEDULE = np.array(
    [
        [["idle", "knocker"]],
        [["flanker", "pursuer"]],
        [["pursuer", "pursuer"]],
        [["blocker", "knocker"]],
        [["other", "idle"]],
    ]
)


@pytest.mark.parametrize("hold", [0, 2])
def test_the_substitute_takes_over_exactly_while_the_behaviour_is_detected(hold):
    team, sub = Constant([0.5, 0.5], n=2), Constant([-1.0, 1.0], n=2)
    policy = LesionedTeam(team, sub, Scripted(SCHEDULE), hold=hold)
    policy.reset(np.zeros(1, np.uint64))
    out = np.stack([policy.act(None, t) for t in range(len(SCHEDULE))])
    detected = np.isin(SCHEDULE, ["flanker", "knocker"])
    expect = detected.copy()
    for t in np.argwhere(detected):  # switched for `hold` iterations after each detection
        expect[t[0] : t[0] + hold + 1, t[1], t[2]] = True
    assert (np.stack([s for _, s in policy.log]) == expect).all()
    assert (out[expect] == [-1.0, 1.0]).all() and (out[~expect] == [0.5, 0.5]).all()
    if hold == 0:
        assert expect[:, 0].tolist() == [
            [False, True],
            [True, False],
            [False, False],
            [False, True],
            [False, False],
        ]


def test_in_the_world_the_heuristic_drives_exactly_the_predator_iterations_labelled_knocker():
    from cone_mj.control import HeuristicPredator
    from cone_mj.evaluate.evaluator import Evaluator
    from cone_mj.tasks import get_task

    ev = Evaluator(
        get_task("pursuit", team_type=2, arena_side=1.0, iterations=40), n_epochs=1, prey="braitenberg"
    )
    arcs = Constant([0.2, 1.0])  # arcing hard: a knocker wherever the prey counts as near
    heuristic = Recorder(HeuristicPredator())
    wide = RoleLabeller(half_side=0.5, sensor_range=2.0, near=2.0, knock_yaw=1.0)
    policy = LesionedTeam(arcs, heuristic, wide, lesioned=("knocker",))
    res = ev.rollout(policy, [1, 2], [0, 0], trace=True)
    switched = np.stack([s for _, s in policy.log])
    roles = np.stack([r for r, _ in policy.log])
    assert (switched == (roles == ROLES.index("knocker"))).all()
    assert 0.05 < switched.mean() < 0.95  # both controllers drive some of the time
    cmd = res.trace["command"][:, :, :3]
    expect = np.where(switched[..., None], np.stack(heuristic.out), np.stack(arcs.out))
    assert np.array_equal(cmd, expect)


def test_lesion_table_on_a_smoke_run_matches_the_runs_held_out_test(tmp_path):
    import json

    from tests.experiment.test_play_team import make_smoke_run

    run = make_smoke_run(tmp_path)
    frame = lesion_table([run])
    assert list(frame.columns[:5]) == ["method", "run", "unlesioned", "lesioned", "percent"]
    row = frame.iloc[0]
    test = json.loads((run / "summary.json").read_text())["test"]
    assert row["method"] == "cone" and row["lifetimes"] == test["lifetimes"]
    assert row["unlesioned"] == pytest.approx(test["capture_fitness"])
    assert 0.0 <= row["switched"] <= 1.0
    assert np.isnan(row["percent"]) == (row["unlesioned"] == 0)
