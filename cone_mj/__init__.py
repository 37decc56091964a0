"""cone_mj: a MuJoCo multi-robot pursuit-evasion benchmark and the reference
implementation of CONE, MESP, CCGA and CNE."""


def __getattr__(name: str):
    """`cone_mj.__version__`: the installed package's version (core/versions.py), read when asked;
    `cone_mj.Problem`: the benchmark as a problem for your own algorithm (experiment/problem.py), imported
    when asked (it composes configs with Hydra)."""
    if name == "__version__":
        from cone_mj.core import versions

        return versions.own()
    if name == "Problem":
        from cone_mj.experiment.problem import Problem

        return Problem
    raise AttributeError(f"module 'cone_mj' has no attribute {name!r}")


def load(task, **kwargs):
    """Build a dm_control environment for a registered task (see cone_mj.env.load)."""
    from cone_mj.env import load as _load  # lazy: keeps `import cone_mj.evo` MuJoCo-free

    return _load(task, **kwargs)


def make_vec(task: str = "pursuit", num_envs: int = 1, **kwargs):
    """A gymnasium VectorEnv of num_envs environments stepped in one mujoco.batch (see cone_mj.env.vector)."""
    from cone_mj.env.vector import PursuitVectorEnv  # needs gymnasium

    return PursuitVectorEnv(task, num_envs, **kwargs)
