"""core/sensor_layout.py owns the sensors: the MJCF IR sites, the counts and the nets' sizes follow its
angles, and a layout the shipped evolved prey cannot read is refused in one line."""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cone_mj.control.braitenberg import sensor_weights
from cone_mj.core import layout
from cone_mj.core.sensor_layout import IR_ANGLES_DEG, IR_HEIGHT, LIGHT_ANGLES_DEG
from cone_mj.world.builder import build
from cone_mj.world.config import PHYSICS, ROBOT_RADIUS, WorldConfig

# The IR sites as assets/mjcf/khepera_body.xml wrote them by hand before the builder generated them:
# the generated ones compile to exactly these floats, so the model (and every run) is unchanged.
HAND_WRITTEN_SITES = [
    ("0 0.0275 0.02", "0 1 0"),
    ("0.019445 0.019445 0.02", "0.707107 0.707107 0"),
    ("0.027082 0.004775 0.02", "0.984808 0.173648 0"),
    ("0.027082 -0.004775 0.02", "0.984808 -0.173648 0"),
    ("0.019445 -0.019445 0.02", "0.707107 -0.707107 0"),
    ("0 -0.0275 0.02", "0 -1 0"),
    ("-0.026563 -0.007118 0.02", "-0.965926 -0.258819 0"),
    ("-0.026563 0.007118 0.02", "-0.965926 0.258819 0"),
]


def test_the_counts_and_genome_sizes_derive_from_the_angles():
    assert (layout.N_IR, layout.N_LIGHT) == (len(IR_ANGLES_DEG), len(LIGHT_ANGLES_DEG)) == (8, 8)
    assert layout.N_INPUTS == layout.N_IR + layout.N_LIGHT + layout.N_HIDDEN
    assert (layout.CONTROLLER_GENES, layout.PREY_GENES) == (144, 50)


@pytest.mark.parametrize("physics", PHYSICS)
def test_the_ir_sites_are_the_angles_and_compile_as_the_hand_written_ones(physics):
    model, lay = build(WorldConfig(physics=physics, n_predators=2, n_prey=1))
    assert lay.ir_adr.shape == (3, layout.N_IR)
    for robot in ("predator_0", "prey_0"):
        for k, deg in enumerate(IR_ANGLES_DEG):
            site = model.site(f"{robot}/ir_{k}")
            a = np.radians(deg)
            np.testing.assert_allclose(
                site.pos, [ROBOT_RADIUS * np.cos(a), ROBOT_RADIUS * np.sin(a), IR_HEIGHT], atol=1e-6
            )
            zaxis = np.zeros(3)
            mujoco.mju_rotVecQuat(zaxis, np.array([0.0, 0.0, 1.0]), site.quat)
            np.testing.assert_allclose(zaxis, [np.cos(a), np.sin(a), 0.0], atol=1e-6)  # facing out
            assert model.sensor(f"{robot}/ir_{k}").objid[0] == site.id
    # the hand-written sites, compiled in a model of their own, give the very same floats
    sites = "".join(
        f'<site name="s{k}" pos="{p}" zaxis="{z}"/>' for k, (p, z) in enumerate(HAND_WRITTEN_SITES)
    )
    ref = mujoco.MjModel.from_xml_string(
        f"<mujoco><worldbody><body>{sites}<geom size='0.01'/></body></worldbody></mujoco>"
    )
    ids = [model.site(f"prey_0/ir_{k}").id for k in range(layout.N_IR)]
    assert model.site_pos[ids].tobytes() == ref.site_pos.tobytes()
    assert model.site_quat[ids].tobytes() == ref.site_quat.tobytes()


NINE_SENSORS = textwrap.dedent("""
    import json, sys
    import cone_mj.core.sensor_layout as sensors
    sensors.IR_ANGLES_DEG = sensors.IR_ANGLES_DEG + (180.0,)  # a 9th IR sensor, looking back
    import numpy as np
    import cone_mj
    from cone_mj.core.layout import CONTROLLER_GENES, N_IR, PREY_GENES
    from cone_mj.evaluate.evaluator import Evaluator
    from cone_mj.tasks.registry import get_task
    from cone_mj.world.builder import build
    from cone_mj.world.config import WorldConfig

    out = {"genes": [N_IR, CONTROLLER_GENES, PREY_GENES]}
    model, lay = build(WorldConfig())
    prey_ir = sum(model.site(i).name.startswith("prey_0/ir_") for i in range(model.nsite))
    out["ir_sites"] = [lay.ir_adr.shape[1], prey_ir]
    task = get_task("pursuit", team_type=1, iterations=30, arena_side=1.0)
    teams = np.random.default_rng(0).uniform(-1, 1, (1, task.n_predators, CONTROLLER_GENES))
    res = Evaluator(task, n_epochs=1, prey="braitenberg").evaluate(teams, np.array([0], np.uint64))
    out["braitenberg"] = int(res.iterations)
    env = cone_mj.load("pursuit", team_type=1, iterations=5, prey="braitenberg", seed=0)
    env.reset()
    out["env_ir"] = list(env.step(np.zeros((task.n_predators, 2))).observation["ir"].shape)
    for prey in ("evolved", "assets/prey/evolved_prey.npz"):
        try:
            Evaluator(task, n_epochs=1, prey=prey)
            out[prey] = None
        except ValueError as e:
            out[prey] = str(e)
    print(json.dumps(out))
""")


def test_a_ninth_ir_sensor_builds_and_runs_and_the_evolved_prey_refuses_it_in_one_line():
    run = subprocess.run(
        [sys.executable, "-c", NINE_SENSORS],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=Path(__file__).resolve().parents[2],
    )
    assert run.returncode == 0, run.stderr[-3000:]
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert out["genes"] == [9, 150, 55]  # 22 + 1 inputs per neuron, 9 + 2 prey genes per neuron
    assert out["ir_sites"] == [9, 9]
    assert out["braitenberg"] > 0  # the Braitenberg prey reads nine sensors and the epoch runs
    assert out["env_ir"] == [2, 9]
    for prey in ("evolved", "assets/prey/evolved_prey.npz"):
        msg = out[prey]
        assert msg is not None and "\n" not in msg
        assert "evolved_prey.npz" in msg and "its weights read 8 IR sensors, the robot has 9" in msg
        assert "prey=braitenberg" in msg


def test_the_braitenberg_weights_derive_from_the_angles():
    left, right, rear, front = sensor_weights()
    assert left.tolist() == [0.6, 1.2, 1.6, 0, 0, 0, 0, 0] and right.tolist() == [
        0,
        0,
        0,
        1.6,
        1.2,
        0.6,
        0,
        0,
    ]
    assert rear.tolist() == [0, 0, 0, 0, 0, 0, 1, 1] and front == (2, 3)
    with pytest.raises(ValueError, match=r"prey='braitenberg' is not allowed .* both sides") as e:
        sensor_weights((90.0, 45.0, 180.0))
    assert "\n" not in str(e.value)


def test_the_ir_include_files_on_disk_are_the_generated_ones():
    """assets/mjcf/khepera_ir_*.xml let the robot files load alone; they must say what the builder
    generates."""
    from cone_mj.core import paths
    from cone_mj.world.builder import ir_includes

    for name, data in ir_includes().items():
        assert paths.mjcf(name).read_bytes() == data, f"{name} is stale: regenerate it from ir_includes()"
    model = mujoco.MjModel.from_xml_path(str(paths.mjcf("khepera.xml")))
    assert sum(model.sensor(i).name.startswith("ir_") for i in range(model.nsensor)) == layout.N_IR
