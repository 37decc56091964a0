"""benchmarks/regime.py's figures at a tiny size equal a direct count: the light sensors' own readings in a
traced rollout of the same teams on the same lifetimes, the capture flags summed, the same start draws."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from cone_mj.analysis.baselines import random_teams
from cone_mj.control import HeuristicPredator, PredatorNet
from cone_mj.core.seeds import heldout_seeds
from cone_mj.experiment.cli import validate
from cone_mj.world.config import SENSOR_RANGE
from cone_mj.world.sensors import light_readings
from cone_mj.world.world import World

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "regime.py"
ITERATIONS = 40  # --tiny's epoch length


def _load():
    spec = importlib.util.spec_from_file_location("bench_regime", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    regime = _load()
    out = tmp_path_factory.mktemp("regime") / "regime.json"
    regime.main(
        ["--tiny", "--protocols", "smoke", "lab", "--tasks", "pursuit:2", "pursuit:10", "--out", str(out)]
    )
    rows = json.loads(out.read_text())["rows"]
    return regime, {(r["protocol"], r["task"]): r for r in rows}


def _traced(plan, policy_of):
    """The script's lifetime (held-out seed 0 of run seed 0), traced, with the policy policy_of(n_epochs)
    builds."""
    ev = plan.factory()
    seeds = heldout_seeds(0, 1)
    sims, epochs = np.repeat(seeds, ev.n_epochs), np.tile(np.arange(ev.n_epochs), len(seeds))
    return ev.rollout(policy_of(ev.n_epochs), sims, epochs, trace=True)


@pytest.mark.parametrize("protocol", ["smoke", "lab"])
def test_in_range_capture_and_distance_match_a_direct_count(run, protocol):
    _, rows = run
    row = rows[(protocol, "pursuit/team_type_2")]
    plan = validate([f"protocol={protocol}", "task.team_type=2", f"protocol.iterations={ITERATIONS}"])[1]
    teams = random_teams(plan, 1)
    policies = {
        "heuristic": lambda n: HeuristicPredator(),
        "random": lambda n: PredatorNet(np.repeat(teams, n, 0)),
    }
    for kind, policy_of in policies.items():
        res = _traced(plan, policy_of)
        seen = res.trace["light"].max(axis=(2, 3)) > 0  # (T, B): some predator's light sensor reads the prey
        assert len(seen) == ITERATIONS
        assert row[kind]["in_range"] == pytest.approx(seen.mean(), abs=1e-12), kind
        capture = res.trace["captured"].sum(axis=(0, 2))  # iterations with the prey immobilized, per epoch
        assert np.array_equal(capture, res.capture)
        assert row[kind]["capture_mean"] == pytest.approx(capture.mean()) and row[kind]["epochs"] == len(
            capture
        )
        assert row[kind]["epochs_with_capture"] == int((capture > 0).sum())
        assert row[kind]["lifetimes_with_capture"] == int(capture.sum() > 0)  # one lifetime at --tiny
    xy = res.trace["pose"][:, :, :3, :2]  # random teams' predators; the heuristic's distance is checked below
    walked = np.linalg.norm(xy[1:] - xy[:-1], axis=-1).sum(axis=0).mean()
    assert row["random"]["distance_mean"] == pytest.approx(walked)
    side = plan.task.world.arena_side
    assert row["heuristic_distance_over_side"] == pytest.approx(row["heuristic"]["distance_mean"] / side)
    assert 0 < row["heuristic"]["distance_mean"] <= ITERATIONS * 0.05 * 1.01  # at most top speed all along


@pytest.mark.parametrize("protocol", ["smoke", "lab"])
def test_start_share_and_arena_figures_match_the_sampler_and_the_world(run, protocol):
    regime, rows = run
    row = rows[(protocol, "pursuit/team_type_2")]
    plan = validate([f"protocol={protocol}", "task.team_type=2"])[1]
    cfg = plan.task.world
    world, rng = World(cfg), np.random.default_rng(regime.START_SEED)
    starts = np.stack([world.sample_starts(rng) for _ in range(regime.TINY["starts"])])
    seen = (
        light_readings(starts[:, :3], starts[:, 3:, :2], cfg.sensor_range, cfg.light_aperture).max(
            axis=(1, 2)
        )
        > 0
    )
    assert row["start_in_range"] == pytest.approx(seen.mean(), abs=1e-12)
    assert row["arena_over_sensor"] == pytest.approx(cfg.arena_side / SENSOR_RANGE)
    top = cfg.predator_speed * cfg.iteration_time  # 0.05 m per iteration on paper
    assert 0.9 * top <= row["top_speed_m_per_iteration"] <= 1.01 * top
    assert row["iterations_to_cross"] == pytest.approx(cfg.arena_side / row["top_speed_m_per_iteration"])


def test_a_task_too_big_for_the_arena_runs_in_the_smallest_that_fits(run):
    _, rows = run
    assert rows[("lab", "pursuit/team_type_10")]["arena_side"] == pytest.approx(0.85)  # 8 robots need 0.83 m
    assert rows[("lab", "pursuit/team_type_10")]["arena_enlarged_to_fit"]
    assert not rows[("lab", "pursuit/team_type_2")]["arena_enlarged_to_fit"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--protocols", "huge"], "--protocols huge is not allowed: choose from smoke, quick, lab"),
        (["--tasks", "pursuit:11"], "--tasks pursuit:11 is not allowed: give NAME:N, one of pursuit:1-10"),
        (["--lifetimes", "0"], "--lifetimes=0 is not allowed"),
        (
            ["--tiny", "--protocols", "smoke", "--tasks", "pursuit:2", "protocol.iterations=0"],
            "protocol.iterations=0 is not allowed",
        ),
    ],
)
def test_a_bad_argument_is_a_one_line_error(run, capsys, argv, message):
    regime, _ = run
    with pytest.raises(SystemExit) as e:
        regime.main(argv)
    err = (str(e.value.code) if isinstance(e.value.code, str) else "") + capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
