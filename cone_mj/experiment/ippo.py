"""`python -m cone_mj.experiment.ippo key=value ...`: train IPPO on a task and protocol, score the policy on
the run's held-out lifetimes and write the run directory (experiment/outside_run) with the policy beside it.

IPPO's own keys: steps= (environment steps; default the protocol's budget, `default_steps`), run_dir=,
worlds= and ppo.<SB3 PPO keyword>=; every other key=value is cone-mj's (task=, protocol=, seed=, prey=,
protocol.iterations=, +task.options.NAME=, ...), and a task family's selector (team_type=, task_id=) stands
for task.<it>=. Defaults: task=pursuit protocol=lab seed=0, as cone_mj.Problem's.
"""

from __future__ import annotations

import io
import math
import sys
from pathlib import Path

import yaml

from cone_mj.core import checks, messages
from cone_mj.core.optional import MissingDependency
from cone_mj.core.outside_presets import IPPO_THREADS
from cone_mj.experiment.rl.policy_file import POLICY
from cone_mj.experiment.rl.training import PPO, WORLDS

PROG = "python -m cone_mj.experiment.ippo"
ALGORITHM = "ippo"
OWN = ("steps", "run_dir", "worlds")
PACKAGES = ("stable-baselines3", "torch", "gymnasium")  # versions.json records them too
DEFAULTS = (("task", "pursuit"), ("protocol", "lab"), ("seed", "0"))
# a built-in run's environment iterations per IPPO environment step at the same core-hours (docs/rl.md: on
# lab team type 2, one core: IPPO 3,348 env steps and the evaluator 9,520 iterations per CPU second)
ITERATIONS_PER_STEP = 3


def default_steps(plan) -> int:
    """The budget: a complete built-in run's environment iterations (generations x evaluations per generation
    x n_epochs x iterations) / ITERATIONS_PER_STEP, about the core-hours of that run."""
    per_run = plan.generations * plan.params.evaluations_per_generation * plan.factory.n_epochs
    return max(1, round(per_run * plan.task.iterations / ITERATIONS_PER_STEP))


def _value(key: str, text: str):
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def parse(argv: list[str]) -> tuple[dict, dict, list[str]]:
    """IPPO's own keys, the PPO keywords and cone-mj's overrides of a command line; ValueError (one line)."""
    from cone_mj.tasks.registry import selectors

    own, ppo, overrides = {}, {}, []
    for arg in argv:
        key, sep, text = arg.partition("=")
        if not sep or not key:
            raise ValueError(f"{arg!r} is not allowed: give key=value (e.g. steps=100000 or protocol=lab)")
        if key in OWN:
            own[key] = _value(key, text)
        elif key.startswith("ppo."):
            name = key[len("ppo.") :]
            if name not in PPO:
                raise ValueError(
                    f"{key} is not allowed: the PPO keys are {', '.join('ppo.' + k for k in PPO)}"
                )
            ppo[name] = _checked_ppo(key, _value(key, text), PPO[name])
        elif key == "resume":
            raise ValueError("resume= is not allowed: an IPPO run starts again in its run_dir (run_dir=DIR)")
        else:
            overrides.append(f"task.{key}={text}" if key in selectors() else arg)
    given = {o.partition("=")[0] for o in overrides}
    return own, ppo, [f"{k}={v}" for k, v in DEFAULTS if k not in given] + overrides


def _checked_ppo(key: str, value, default):
    if isinstance(default, list):
        if not isinstance(value, list) or not value or not all(type(v) is int and v >= 1 for v in value):
            raise checks.CheckError(key, value, "give a list of layer sizes >= 1, e.g. [64,64]")
        return value
    if isinstance(default, int):
        return checks.integer(key, value, 1)
    return checks.real(key, value, 0.0, 1.0 if key in ("ppo.gamma", "ppo.gae_lambda") else math.inf)


def prepare(argv: list[str]) -> tuple[dict, dict, object, int, int, dict]:
    """A command line's own keys, PPO keywords, plan, steps, worlds and the settings config.yaml records."""
    from cone_mj.experiment.cli import validate

    own, ppo, overrides = parse(argv)
    _, plan = validate(overrides)  # UsageError (a ValueError): cone-mj's own line
    steps = checks.integer("steps", own.get("steps", default_steps(plan)), 1)
    worlds = checks.integer("worlds", own.get("worlds", WORLDS), 1, 4096)
    rollout = worlds * plan.task.n_predators * {**PPO, **ppo}["n_steps"]
    if rollout < 2:
        raise ValueError(
            f"worlds={worlds} is not allowed with ppo.n_steps=1 and one predator: PPO needs 2 steps"
        )
    return own, ppo, plan, steps, worlds, {"worlds": worlds, "ppo": {**PPO, **ppo}, "threads": IPPO_THREADS}


def planned_config(argv: list[str]) -> dict:
    """The config.yaml a command line's run writes, without training (a campaign's job key and name)."""
    from cone_mj.experiment.outside_run import outside_config

    _, _, plan, steps, _, settings = prepare(argv)
    return outside_config(plan.config, ALGORITHM, "policy", steps, settings)


def run(argv: list[str]) -> dict:
    """Train, score and write one IPPO run; its summary."""
    from cone_mj.experiment.outside_run import OutsideRun
    from cone_mj.experiment.rl.scoring import policy_test, sb3_actions
    from cone_mj.experiment.rl.training import require, train
    from cone_mj.resolve.task import task_tag
    from cone_mj.rundir.files import stamp

    own, ppo, plan, steps, worlds, settings = prepare(argv)
    require()
    cfg = plan.config
    name = f"{stamp()}_{ALGORITHM}_{task_tag(cfg['task'])}_{cfg['protocol']['name']}_seed{plan.seed}"
    run_dir = Path(str(own.get("run_dir") or Path("runs") / name))
    out = OutsideRun(run_dir, plan, ALGORITHM, "policy", steps, params=settings, columns=("env_steps",))
    out.start(packages=PACKAGES)  # one line, nothing written, for a run_dir holding another run
    print(
        f"{PROG}: training {ALGORITHM} on {plan.task.name} (protocol {cfg['protocol']['name']}, "
        f"{cfg['prey']['file'] or cfg['prey']['name']} prey), seed {plan.seed}: {steps} environment steps, "
        f"{worlds} worlds x {plan.task.n_predators} predators, run directory {run_dir}",
        flush=True,
    )
    try:
        model, info = train(plan, steps, worlds=worlds, ppo=ppo, record=out.record)
        test = policy_test(plan, sb3_actions(model.policy))
        saved = io.BytesIO()
        model.save(saved)
        fields = {k: info[k] for k in info if k != "best"} | {"policy": POLICY}
        return out.finish(test, best=info["best"], files={POLICY: saved.getvalue()}, fields=fields)
    finally:
        out.close()


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] in (["-h"], ["--help"]):
        print(__doc__)
        return 0
    try:
        summary = run(argv)
    except (ValueError, MissingDependency) as e:
        messages.error(checks.one_line(e), prog=PROG)
        return 2
    t = summary["test"]
    print(
        f"{ALGORITHM}: {summary['env_steps']} environment steps in {summary['train_cpu_seconds']:.0f} CPU s "
        f"({summary['env_steps_per_cpu_second']:.0f} per CPU s); the policy on {t['lifetimes']} held-out "
        f"lifetimes: capture fitness {t['capture_fitness']:.4g} +- {t['capture_fitness_sd']:.3g}, "
        f"captures in {t['lifetimes_with_capture']}/{t['lifetimes']}\nrun directory: {summary['run_dir']}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
