"""The Gymnasium ids (cone_mj/Pursuit-v0, cone_mj/Validation-v0), registered when gymnasium is imported.

Gymnasium 1.x loads no plugin entry points, so the wheel installs this file as a top-level module with a
`.pth` line that runs `install()` at interpreter start: a finder that waits for `import gymnasium` and then
registers the ids (strings only: `gymnasium.make` imports cone_mj). Standard library only, so a start costs
nothing more; the ids and their registration are cone_mj.env.gym's (tests/env/test_rl_toolchain.py).
"""

import sys

ENV_IDS = {"cone_mj/Pursuit-v0": "pursuit", "cone_mj/Validation-v0": "validation"}


def register(gymnasium=None) -> None:
    """Register the ids with gymnasium (once), as cone_mj.env.gym.register does."""
    if gymnasium is None:
        import gymnasium
    for env_id, task in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                env_id,
                entry_point="cone_mj.env.gym:PursuitGymEnv",
                vector_entry_point="cone_mj.env.vector:PursuitVectorEnv",
                kwargs={"task": task},
            )


class GymnasiumFinder:
    """A sys.meta_path finder that registers the ids right after gymnasium's own import, then steps aside."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname != "gymnasium":
            return None
        for finder in sys.meta_path:
            spec = (
                None
                if finder is self
                else getattr(finder, "find_spec", lambda *a: None)(fullname, path, target)
            )
            if spec is not None:
                break
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        run = spec.loader.exec_module

        def exec_module(module):
            run(module)
            uninstall()
            register(module)

        spec.loader.exec_module = exec_module
        return spec


def install() -> None:
    """Register now if gymnasium is imported, else once it is (the .pth line's call)."""
    if "gymnasium" in sys.modules:
        register(sys.modules["gymnasium"])
    elif not any(type(f).__name__ == GymnasiumFinder.__name__ for f in sys.meta_path):
        sys.meta_path.insert(0, GymnasiumFinder())


def uninstall() -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if type(f).__name__ != GymnasiumFinder.__name__]
