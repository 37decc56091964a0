"""A campaign's jobs: its spec (campaign.yaml) read and checked, each job's key (analysis/identity.py) and its
state from the committed runs, the work directory and the parked copies (done, collect, resume, unpark or
new)."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import yaml

from cone_mj import rundir
from cone_mj.analysis.identity import job_key
from cone_mj.campaign import parking
from cone_mj.core.checks import is_run_seed, one_line
from cone_mj.resolve.config_schema import migrate
from cone_mj.rundir.files import HYDRA_DIR

KEYS = {
    "overrides",
    "methods",
    "seeds",
    "commit",
    "verdict",
    "runner",
}  # verdict: read by cone_mj.campaign.judge
# what runs an experiment's jobs: cone-mj (the methods), or IPPO's command (methods: [ippo]; docs/rl.md)
RUNNERS = ("cone-mj", "ippo")
IPPO_MODULE = "cone_mj.experiment.ippo"
VERDICT_KEYS = {"question", "focus", "against", "family", "margin"}
# family: the comparisons each question's Bonferroni threshold divides 0.05 by
FAMILY_KEYS = ("methods", "baselines")
WORKTREE_PREFIX = "src-"  # <work>/src-<commit>: a pinned commit's worktree (tools/campaign.py makes it)


class SpecError(ValueError):
    """A campaign spec that cannot be read (one line)."""


@dataclasses.dataclass(frozen=True)
class CampaignJob:
    """One method and seed of an experiment: the command that runs it, the key its run directories match."""

    experiment: str
    method: str
    seed: int
    overrides: tuple[str, ...]
    commit: str | None  # None: the running checkout's code
    name: str = ""  # <method>_<task tag>_seed<N>, as cone-mj-collect names the committed run
    # what a run directory must match to be this job's: analysis.identity.job_key of its config
    key: tuple = ()
    runner: str = "cone-mj"  # RUNNERS

    def command(self, run_dir: Path) -> list[str]:
        """The command line that starts this job into run_dir."""
        if self.runner == "ippo":
            return [
                sys.executable,
                "-m",
                IPPO_MODULE,
                *self.overrides,
                f"seed={self.seed}",
                f"run_dir={run_dir}",
            ]
        return [
            sys.executable,
            "-m",
            "cone_mj",
            *self.overrides,
            f"method={self.method}",
            f"seed={self.seed}",
            "workers=1",
            f"hydra.run.dir={run_dir}",
        ]

    def resume_command(self, run_dir: Path) -> list[str]:
        """The command line that continues this job's interrupted run_dir (an IPPO run starts again in it)."""
        if self.runner == "ippo":
            return self.command(run_dir)
        return [sys.executable, "-m", "cone_mj", f"resume={run_dir}"]


def read_spec(path: str | Path) -> dict[str, dict]:
    """experiment -> {overrides, methods, seeds, commit}; SpecError naming the bad entry."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise SpecError(f"{path}: {one_line(e)}") from None
    experiments = data.get("experiments") if isinstance(data, dict) else None
    if not isinstance(experiments, dict) or not experiments:
        raise SpecError(
            f"{path}: it needs a mapping 'experiments: {{NAME: {{overrides, methods, seeds, commit}}}}'"
        )
    for name, e in experiments.items():
        if not isinstance(e, dict) or set(e) - KEYS or not {"overrides", "methods", "seeds"} <= set(e):
            raise SpecError(
                f"{path}: experiment {name!r} needs overrides, methods, seeds (and may give commit)"
            )
        seeds = e["seeds"]
        if not isinstance(seeds, list) or not seeds or any(not is_run_seed(s) for s in seeds):
            raise SpecError(
                f"{path}: experiment {name!r}: seeds={seeds!r} is not allowed: a list of integers >= 0"
            )
        for key in ("overrides", "methods"):
            if not isinstance(e[key], list) or not all(isinstance(v, str) for v in e[key]):
                raise SpecError(f"{path}: experiment {name!r}: {key} must be a list of strings")
        runner = e.get("runner", "cone-mj")
        if runner not in RUNNERS or (runner == "ippo" and e["methods"] != ["ippo"]):
            raise SpecError(
                f"{path}: experiment {name!r}: runner={runner!r} is not allowed: give one of "
                f"{', '.join(RUNNERS)} (runner ippo with methods: [ippo])"
            )
        v = e.get("verdict")
        if v is not None:
            _check_verdict(path, name, v)
        if v is not None and v.get("focus", "cone") not in e["methods"]:
            raise SpecError(
                f"{path}: experiment {name!r}: verdict focus={v.get('focus', 'cone')!r} is not allowed: "
                f"it must be one of its methods ({', '.join(e['methods'])})"
            )
    return experiments


def _check_verdict(path: Path, name: str, v) -> None:
    """A verdict block: question, focus strings; against an experiment folder or a list of them; family
    {methods, baselines} positive integers; margin {value column: a positive number} (TOST's); SpecError
    naming what is wrong."""
    where = f"{path}: experiment {name!r}: verdict"
    if not isinstance(v, dict) or set(v) - VERDICT_KEYS:
        raise SpecError(f"{where}={v!r} is not allowed: a mapping of {', '.join(sorted(VERDICT_KEYS))}")
    text = [x for k, x in v.items() if k in ("question", "focus")]
    against = v.get("against", "")
    folders = isinstance(against, str) or (
        isinstance(against, list) and against and all(isinstance(x, str) and x for x in against)
    )
    if not folders or not all(isinstance(x, str) for x in text):
        raise SpecError(
            f"{where}={v!r} is not allowed: question and focus are strings, against a folder or a list of "
            "them"
        )
    family, margin = v.get("family"), v.get("margin")
    if family is not None and (
        not isinstance(family, dict)
        or set(family) - set(FAMILY_KEYS)
        or not all(type(n) is int and n > 0 for n in family.values())
    ):
        raise SpecError(
            f"{where} family={family!r} is not allowed: a mapping of {', '.join(FAMILY_KEYS)} to "
            "integers > 0 (the comparisons each question's Bonferroni threshold divides 0.05 by)"
        )
    if margin is not None and (
        not isinstance(margin, dict)
        or not margin
        or not all(isinstance(k, str) and type(m) in (int, float) and m > 0 for k, m in margin.items())
    ):
        raise SpecError(
            f"{where} margin={margin!r} is not allowed: a mapping of value columns (e.g. "
            "test_capture_fitness) to numbers > 0 (the equivalence tests' margin, in the value's units)"
        )


def expand(spec: dict[str, dict], conf_of=None) -> list[CampaignJob]:
    """Every job of the spec, experiment by experiment, seed-major; each composed once for its name, a pinned
    job from its commit's conf/ (`conf_of(commit)`, None: this checkout's), since that is what its run
    composes (a default changed since, e.g. MESP's credit, would otherwise give another key)."""
    from cone_mj.campaign.collect import name_of
    from cone_mj.experiment.cli import UsageError

    jobs = []
    for exp, e in spec.items():
        for seed in e["seeds"]:
            for method in e["methods"]:
                overrides, runner = tuple(e["overrides"]), e.get("runner", "cone-mj")
                commit = None if e.get("commit") is None else str(e["commit"])
                conf = conf_of(commit) if conf_of is not None and commit is not None else None
                try:
                    config = _planned(runner, [*overrides, f"method={method}", f"seed={seed}"], conf)
                except (UsageError, ValueError) as err:
                    raise SpecError(f"experiment {exp!r}, method={method} seed={seed}: {err}") from None
                key = job_key(config)
                jobs.append(CampaignJob(exp, method, seed, overrides, commit, name_of(config), key, runner))
    return jobs


def _planned(runner: str, argv: list[str], conf: Path | None = None) -> dict:
    """The config a job's run will write: cone-mj's composed config (from `conf`, a pinned commit's conf/),
    or IPPO's (no method=: cone's budget)."""
    from cone_mj.experiment.cli import compose
    from cone_mj.resolve.config_schema import to_plain

    if runner == "ippo":
        from cone_mj.experiment.ippo import planned_config

        return planned_config([a for a in argv if a != "method=ippo"])
    return to_plain(compose(argv, conf))


def _run_dirs(root: Path | None) -> dict[tuple, list[Path]]:
    """job key -> the run directories under root (not Hydra's copies, nor the worktrees' committed runs)."""
    found: dict[tuple, list[Path]] = {}
    for config in sorted(root.rglob(rundir.CONFIG)) if root is not None and root.is_dir() else []:
        d = config.parent
        if HYDRA_DIR in d.parts or any(
            p.startswith((WORKTREE_PREFIX, ".")) for p in d.relative_to(root).parts
        ):
            continue  # Hydra's copies, the worktrees' committed runs and half-written copies
        try:
            found.setdefault(job_key(migrate(rundir.read_config(d))), []).append(d)
        except (ValueError, KeyError, TypeError):
            continue  # not a run directory of this version
    return found


def states(
    jobs: list[CampaignJob], runs: Path, work: Path, parked: Path | None = None
) -> list[tuple[CampaignJob, str, Path | None]]:
    """(job, state, run directory): done (committed), collect (finished under work), resume (interrupted: the
    directory with most generations), unpark (a parked copy under `parked` is further than any under work) or
    new."""
    found, kept = _run_dirs(work), _run_dirs(parked)
    out = []
    for job in jobs:
        if (runs / job.experiment / job.name / rundir.SUMMARY).is_file():
            out.append((job, "done", runs / job.experiment / job.name))
            continue
        dirs, copies = found.get(job.key, []), kept.get(job.key, [])
        finished = [d for d in dirs if (d / rundir.SUMMARY).is_file()]
        if finished:
            out.append((job, "collect", finished[0]))
        elif dirs or copies:
            best = max([*dirs, *copies], key=parking.rows)  # the first of equals: work before parked
            out.append((job, "resume" if best in dirs else "unpark", best))
        else:
            out.append((job, "new", work / job.experiment / job.name))
    return out


def code_dirs(commits, work: Path, given: dict[str, Path], make=None, spec: str = "SPEC") -> dict[str, Path]:
    """commit -> the directory whose cone_mj its jobs run: `given` (--code COMMIT=DIR), else `make(commit)` (a
    caller that makes worktrees: tools/campaign.py), else <work>/src-<commit>; SpecError names a missing
    one."""
    found = {}
    for commit in dict.fromkeys(commits):
        path = given.get(commit) or (
            make(commit) if make is not None else work / f"{WORKTREE_PREFIX}{commit}"
        )
        if not Path(path).is_dir():
            raise SpecError(
                f"commit {commit} has no worktree: {path} is missing (python tools/campaign.py {spec} "
                f"--work {work} makes it, or give --code {commit}=DIR)"
            )
        found[commit] = Path(path)
    return found
