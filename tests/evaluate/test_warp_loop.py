"""eval=warp's device loop (cone_mj/evaluate/warp_epoch.py) on Warp's CPU device: SPEC §11's agreement with
eval=local and the host loop at small sizes (the benchmark: benchmarks/warp_agreement.py --loop), the copies a
batch makes, and bad genotype batches refused before any upload. Marker gpu (CONE_MJ_WARP_TESTS=1)."""

import importlib.util

import numpy as np
import pytest

from cone_mj.world.config import PHYSICS

pytestmark = [
    pytest.mark.gpu,
    pytest.mark.skipif(importlib.util.find_spec("mujoco_warp") is None, reason="MuJoCo Warp not installed"),
]


@pytest.fixture
def agree():
    from cone_mj.evaluate import warp_loop_agreement

    return warp_loop_agreement


@pytest.mark.parametrize("physics", PHYSICS)
def test_device_loop_trajectories_follow_c_mujoco_and_the_host_loop_within_1e4_m(physics, agree):
    r = agree.loop_trajectory_error(physics, n_worlds=4, iterations=50)
    assert r["touches"] == 0  # open space
    assert r["max_error_m_device_vs_c"] < 1e-4, r["error_m_by_iteration"]["device_vs_c"]
    assert r["max_error_m_device_vs_host_loop"] < 1e-4


@pytest.mark.parametrize("physics", PHYSICS)
def test_random_teams_rank_on_the_device_loop_as_on_eval_local_and_the_host_loop(physics, agree):
    r = agree.loop_rank_agreement(physics, teams=8, n_epochs=1, iterations=60)
    assert r["spearman_device_vs_local"] >= 0.9 and r["spearman_device_vs_host_loop"] >= 0.9, r


def test_a_trained_team_captures_on_the_device_loop_as_on_eval_local(agree):
    # 16 epochs resolve only gross errors (an epoch scores 0 or about 100-250): a broken capture rule or
    # fitness scores 0 everywhere. SPEC §11's 15 % is the benchmark's (benchmarks/warp_agreement.py --loop,
    # 100 epochs).
    try:
        r = agree.loop_capture_statistics("planar", epochs=16, engines=("local", "device_loop"))
    except FileNotFoundError:
        pytest.skip("the trained team lives in the checkout's docs/results")
    assert r["local_mean"] > 0 and r["device_loop_mean"] > 0, r
    assert abs(r["device_loop_epochs_with_capture"] - r["local_epochs_with_capture"]) <= 0.25, r


def test_the_heuristic_predators_capture_on_the_device_loop_as_on_eval_local(agree):
    # 8 epochs resolve only gross errors (an epoch scores 0 or about 20-220); SPEC §11's 15 % is the
    # benchmark's (benchmarks/warp_agreement.py --loop-only --team-types 2, --epochs 100 or more)
    r = agree.loop_heuristic_captures(2, "planar", epochs=8, engines=("local", "device_loop"))
    assert r["local_mean"] > 0 and r["device_loop_mean"] > 0, r
    assert abs(r["device_loop_epochs_with_capture"] - r["local_epochs_with_capture"]) <= 0.25, r


def _evaluator(iterations=20, nworld=4, prey=None, labeller=None, **opts):
    from cone_mj.evaluate.warp_evaluator import WarpEvaluator
    from cone_mj.tasks import get_task

    task = get_task("pursuit", team_type=2, physics="planar", arena_side=0.8, iterations=iterations, **opts)
    return WarpEvaluator(task, n_epochs=1, device="cpu", nworld=nworld, prey=prey, labeller=labeller)


def _batched_prey(n=4):
    from cone_mj.control.nets import PreyNet

    rng = np.random.default_rng(5)
    return PreyNet(rng.uniform(-2, 2, (n, 5, 8)), rng.uniform(-2, 2, (n, 2, 5)))


# predators, prey, labeller: whatever a batch holds (the nets' genotypes or none for the heuristic, batched
# prey nets, the start poses and the noise seeds), it goes up in one copy
COPY_CASES = {
    "nets": ("nets", None, None),
    "heuristic, batched prey nets, sensory labels": ("heuristic", "batched", "sensory"),
    "heuristic, braitenberg prey": ("heuristic", "braitenberg", None),
}


@pytest.mark.parametrize("case", list(COPY_CASES))
def test_a_batch_makes_1_upload_and_1_download_whatever_its_iterations(case):
    from cone_mj.control import HeuristicPredator, PredatorNet
    from cone_mj.evaluate.warp_meter import HostMeter

    kind, prey, labeller = COPY_CASES[case]
    nets = PredatorNet(np.random.default_rng(0).uniform(-1, 1, (4, 3, 144)))
    predators = nets if kind == "nets" else HeuristicPredator()
    seeds, epochs = np.arange(4, dtype=np.uint64), np.zeros(4, dtype=int)
    launches = {}
    for iterations in (3, 12):
        ev = _evaluator(
            iterations=iterations, prey=_batched_prey() if prey == "batched" else prey, labeller=labeller
        )
        ev.rollout(predators, seeds, epochs)  # warm: kernels loaded, the batch and its buffers allocated
        loop = ev._device_loop
        before = dict(loop.copies)
        with HostMeter() as meter:
            res = ev.rollout(predators, seeds, epochs)
        assert {k: loop.copies[k] - before[k] for k in before} == {"up": 1, "down": 1}
        assert (meter.counts["assign"], meter.counts["numpy"], meter.counts["copy"]) == (1, 1, 0), (
            meter.counts
        )
        assert res.iterations == 4 * iterations
        launches[iterations] = meter.launches
    per_iteration = (launches[12] - launches[3]) / 9  # none of them copies
    # random nets touch nothing: the same launches every iteration; the heuristic reaches the prey, and MuJoCo
    # Warp's solver iterates while in contact (its capture_while reads its flag in place on the CPU device)
    assert per_iteration == int(per_iteration) or kind == "heuristic", launches
    assert per_iteration < (600 if kind == "nets" else 700), launches


def test_the_device_loop_takes_the_heuristic_batched_prey_and_both_labellers_not_traces_or_others():
    from cone_mj.control import HeuristicPredator, PredatorNet
    from cone_mj.control.braitenberg import BraitenbergPrey
    from cone_mj.evaluate.warp_epoch import supports
    from cone_mj.tasks.behaviour import MotorLabeller

    nets, heuristic = PredatorNet(np.zeros((4, 3, 144))), HeuristicPredator()
    for predators in (nets, heuristic):
        for prey in (_batched_prey(), BraitenbergPrey()):
            for labeller in ("motor", "sensory"):
                assert supports(predators, prey, labeller)
            assert not supports(predators, prey, None, trace=True)

    class Labeller(MotorLabeller):  # a subclass may classify otherwise: the host loop runs it
        pass

    class Chaser(HeuristicPredator):
        pass

    assert not supports(nets, BraitenbergPrey(), Labeller())
    assert not supports(Chaser(), BraitenbergPrey(), None)


@pytest.mark.parametrize(
    "n, nan, says",
    [
        (3, False, "batched prey nets of 3 worlds are not allowed for a batch of 4 epochs"),
        (4, True, "batched prey nets hold 1 non-finite weights (NaN or inf)"),
    ],
)
def test_batched_prey_nets_of_another_size_or_with_nan_are_one_line_before_any_upload(n, nan, says):
    from cone_mj.control import HeuristicPredator

    prey = _batched_prey(n)
    if nan:
        prey.w_out[2, 1, 3] = np.nan
    ev = _evaluator(prey=prey)
    with pytest.raises(ValueError) as e:
        ev.rollout(HeuristicPredator(), np.arange(4, dtype=np.uint64), np.zeros(4, dtype=int))
    assert says in str(e.value) and "\n" not in str(e.value)
    assert ev._device_loop.copies == {"up": 0, "down": 0}


def test_the_same_batch_twice_on_one_device_gives_the_same_results():
    ev = _evaluator(approach_weight=0.3, approach_rule="closest_k")
    teams = np.random.default_rng(1).uniform(-1, 1, (3, 3, 144))
    a, b = (ev.evaluate(teams, np.arange(3, dtype=np.uint64)) for _ in range(2))
    for f in ("fitness", "capture_fitness", "switches", "possible", "label_counts"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f


@pytest.mark.parametrize(
    "bad, says",
    [
        (lambda t: np.where(np.arange(t.size).reshape(t.shape) == 7, np.nan, t), "1 non-finite genes"),
        (lambda t: t[..., :100], "teams of shape (2, 3, 100) are not allowed on eval=warp"),
        (lambda t: t[:, :2], "teams of shape (2, 2, 144) are not allowed on eval=warp"),
    ],
)
def test_a_bad_genotype_batch_is_one_line_before_any_upload(bad, says):
    ev = _evaluator()
    teams = bad(np.random.default_rng(2).uniform(-1, 1, (2, 3, 144)))
    with pytest.raises(ValueError) as e:
        ev.evaluate(teams, np.arange(2, dtype=np.uint64))
    assert says in str(e.value) and "\n" not in str(e.value)
    assert ev._device_loop.copies == {"up": 0, "down": 0}


def test_a_capture_agreement_is_within_outside_or_undecided_by_its_paired_interval():
    from cone_mj.evaluate.warp_loop_agreement import relative_difference_interval, within_margin

    rng = np.random.default_rng(3)
    b = rng.exponential(20.0, 400)
    near = b * 1.05 + rng.normal(0, 0.5, 400)  # paired and 5 % above: a narrow interval about +5 %
    low, high = relative_difference_interval(near, b)
    assert low < (near.mean() - b.mean()) / b.mean() < high and high - low < 0.05
    assert within_margin([low, high]) == "within"
    far = b * 1.4 + rng.normal(0, 0.5, 400)
    assert within_margin(relative_difference_interval(far, b)) == "outside"
    unpaired = rng.exponential(20.0, 30)  # 30 independent epochs: too few to tell 15 %
    assert within_margin(relative_difference_interval(unpaired, b[:30])) == "undecided"
    assert within_margin([-0.2, -0.16]) == "outside" and within_margin([-0.15, 0.15]) == "within"
