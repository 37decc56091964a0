"""eval=ray (a local Ray with num_cpus=2, started by the pool) gives the same run as eval=local."""

from cone_mj.experiment.cli import validate
from cone_mj.experiment.run import run_experiment

from .helpers import same_results


def test_eval_ray_equals_eval_local(tmp_path):
    import ray
    smoke = ["protocol=smoke", "protocol.generations=2", "seed=11", "workers=2"]
    local, remote = tmp_path / "local", tmp_path / "ray"
    local.mkdir()
    remote.mkdir()
    run_experiment(validate(smoke)[1], local)
    try:
        summary = run_experiment(validate([*smoke, "eval=ray"])[1], remote)  # ray.init(num_cpus=2) ... shutdown
    finally:
        if ray.is_initialized():
            ray.shutdown()
    assert not ray.is_initialized()
    assert summary["complete"]
    same_results(local, remote)
