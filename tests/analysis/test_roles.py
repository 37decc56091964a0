"""The role labeller on scripted scenes (hand-placed poses and velocities), its trace helpers, and the role
composition of a run's best team."""

import numpy as np
import pytest

from cone_mj.analysis.roles import (
    ROLES,
    RoleLabeller,
    capture_mask,
    composition,
    label_trace,
    trace_velocity,
)

LAB = RoleLabeller(half_side=0.5, top_speed=0.5)


def scene(predators, prey=((0.0, 0.0, 0.0, 0.4, 0.0, 0.0),)):
    """Role names of predators given as (x, y, heading, vx, vy, yaw rate) around prey given the same way."""
    rows = np.array([*predators, *prey], dtype=float)
    names = LAB.classify(rows[None, :, :3], rows[None, :, 3:], len(predators))
    return [ROLES[i] for i in names[0]]


def test_the_five_roles_around_a_prey_running_east():
    assert scene(
        [
            (-0.15, 0.00, 0.0, 0.40, 0.00, 0.0),  # behind it, chasing
            (0.15, 0.00, np.pi, -0.30, 0.00, 0.0),  # in front of it, coming at it
            (-0.03, 0.07, 0.0, 0.40, 0.00, 0.0),  # close at its left rear side, running along
            (0.00, -0.07, 0.3, 0.30, 0.10, 6.0),  # close at its side, turning hard: circling into it
            (0.00, 0.20, 1.0, 0.00, 0.00, 0.0),  # standing still
        ]
    ) == ["pursuer", "blocker", "flanker", "knocker", "idle"]


def test_still_predators_holding_the_prey_keep_the_role_of_their_place():
    held = ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0),)  # a captured prey facing east
    assert scene(
        [
            (-0.06, 0.00, 0.0, 0.0, 0.0, 0.0),  # pressing it from behind
            (0.00, 0.06, 0.0, 0.0, 0.0, 0.0),  # pressing its side
            (0.06, 0.00, np.pi, 0.0, 0.0, 0.0),  # pressing its front
        ],
        prey=held,
    ) == ["pursuer", "flanker", "blocker"]


def test_far_or_leaving_predators_take_no_part():
    assert scene(
        [
            (-0.40, 0.30, 0.0, 0.40, 0.00, 0.0),  # beyond the sensor range
            (-0.15, 0.00, np.pi, -0.40, 0.00, 0.0),  # behind it, moving away
            (0.40, 0.40, 0.0, 0.01, 0.00, 0.0),  # far and still: idle all the same
        ]
    ) == ["other", "other", "idle"]


def test_a_pinned_prey_is_blocked_from_the_open_side_and_a_moving_prey_by_its_way():
    # the prey stands against the east wall facing it: its way out is west, so a predator west of it blocks
    pinned = (0.47, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert scene([(0.32, 0.0, 0.0, 0.4, 0.0, 0.0)], prey=(pinned,)) == ["blocker"]
    # in the open the same still prey goes where it faces: the same predator is behind it, chasing
    free = (0.1, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert scene([(-0.05, 0.0, 0.0, 0.4, 0.0, 0.0)], prey=(free,)) == ["pursuer"]
    # a moving prey's way is its velocity, whatever it faces
    backwards = (0.0, 0.0, np.pi, 0.4, 0.0, 0.0)
    assert scene([(0.15, 0.0, np.pi, -0.3, 0.0, 0.0)], prey=(backwards,)) == ["blocker"]


def test_each_predator_is_named_against_its_nearest_prey():
    two = ((0.0, 0.0, 0.0, 0.4, 0.0, 0.0), (0.3, 0.3, np.pi / 2, 0.0, 0.4, 0.0))
    assert scene([(-0.15, 0.0, 0.0, 0.4, 0.0, 0.0), (0.3, 0.45, -np.pi / 2, 0.0, -0.3, 0.0)], prey=two) == [
        "pursuer",
        "blocker",
    ]


def test_trace_velocity_and_label_trace_recover_a_scripted_chase():
    dt, t = 0.1, np.arange(10)[:, None]
    prey = np.concatenate([0.04 * t, 0 * t, 0 * t], axis=1)  # 0.4 m/s east
    pred = prey + np.array([-0.15, 0.0, 0.0])
    pose = np.stack([pred, prey], axis=1)[:, None]  # (T, B=1, R=2, 3)
    vel = trace_velocity(pose, dt)
    assert np.allclose(vel[..., 0], 0.4) and np.allclose(vel[..., 1:], 0.0)
    roles = label_trace({"pose": pose}, LAB, 1, dt)
    assert roles.shape == (10, 1, 1) and (roles == ROLES.index("pursuer")).all()


def test_capture_mask_covers_captures_their_lead_and_near_captures():
    n_t = 40
    pose = np.zeros((n_t, 1, 4, 3))
    pose[:, 0, :3, 0] = [0.5, 0.6, 0.7]  # predators far from the prey at the origin
    captured = np.zeros((n_t, 1, 1), bool)
    captured[30:33] = True
    pose[5:7, 0, :2, 0] = [0.08, -0.08]  # two predators close to it at iterations 5-6
    mask = capture_mask({"pose": pose, "captured": captured}, 3, lead=20)[:, 0]
    assert np.flatnonzero(mask).tolist() == [5, 6, *range(10, 33)]


def test_composition_is_the_fraction_of_masked_iterations_per_role():
    roles = np.array([[[0, 4]], [[0, 4]], [[2, 4]], [[3, 1]]])  # (T=4, B=1, n=2)
    mask = np.array([[True], [True], [True], [False]])
    frac = composition(roles, mask)
    assert frac.shape == (2, len(ROLES))
    assert np.allclose(frac[0, :3], [2 / 3, 0, 1 / 3]) and frac[1, ROLES.index("idle")] == 1.0
    assert np.allclose(composition(roles, np.zeros_like(mask)), 0.0)


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    from tests.experiment.test_play_team import make_smoke_run

    return make_smoke_run(tmp_path_factory.mktemp("smoke"))


def test_role_composition_of_a_run_is_a_frame_per_predator_and_role(smoke_run):
    from cone_mj.analysis.roles import role_composition

    frame = role_composition(smoke_run, lifetimes=2, iterations=30)
    assert list(frame.columns) == ["run", "method", "task", "predator", "role", "fraction", "iterations"]
    assert len(frame) == 3 * len(ROLES) and set(frame["role"]) == set(ROLES)
    sums = frame.groupby("predator")["fraction"].sum()
    assert np.allclose(sums, 1.0) or (frame["iterations"] == 0).all()
    every = role_composition(smoke_run, lifetimes=2, iterations=30, during="all")
    assert (every["iterations"] == 2 * 30).all() and np.allclose(
        every.groupby("predator")["fraction"].sum(), 1.0
    )
