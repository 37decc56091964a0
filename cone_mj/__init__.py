"""cone_mj: a MuJoCo multi-robot pursuit-evasion benchmark and the reference
implementation of CONE, MESP, CCGA and CNE."""

__all__ = ["Problem", "load", "make_vec"]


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
    """Build a dm_control environment for a registered task (cone_mj.env.load, imported when called).

    Args:
        task (str): the registered task: "pursuit" or "validation" (or an entry point's family).
        **kwargs (Any): cone_mj.env.load's: seed, prey, the family's selector (team_type, task_id) and
            world and task settings (arena_side, iterations, ...).

    Returns:
        (cone_mj.env.PursuitEnvironment): the dm_control environment, one episode per epoch.
    """
    from cone_mj.env import load as _load  # lazy: keeps `import cone_mj.evo` MuJoCo-free

    return _load(task, **kwargs)


def make_vec(task: str = "pursuit", num_envs: int = 1, **kwargs):
    """Build a gymnasium VectorEnv of `num_envs` environments stepped in one mujoco.batch (needs gymnasium).

    Args:
        task: the registered task, as for `load`.
        num_envs: the number of environments.
        **kwargs (Any): PursuitVectorEnv's: seed, prey, nthread and the task's settings (team_type, ...).

    Returns:
        (cone_mj.env.vector.PursuitVectorEnv): the vector environment.
    """
    from cone_mj.env.vector import PursuitVectorEnv  # needs gymnasium

    return PursuitVectorEnv(task, num_envs, **kwargs)
