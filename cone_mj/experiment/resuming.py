"""`resume=`: the path as any shell gives it, the overrides allowed beside it, the version check, and the run
itself (its stop prints the one command that continues it, pasteable as printed)."""

from __future__ import annotations

import sys
from pathlib import Path

from cone_mj import rundir
from cone_mj.core import versions
from cone_mj.experiment import stopping
from cone_mj.experiment.errors import UsageError
from cone_mj.experiment.errors import report as _error

# overrides allowed next to resume= (they do not change results); render= applies to this resume only
RESUME_KEYS = ("workers", "eval", "render", "logger")
# given with resume=: continue a run although mujoco or numpy differ from the versions it started with
ALLOW_VERSIONS = "allow_version_change"


def path_of(value: str) -> Path:
    """The directory `resume=<value>` names: the value as the shell gave it (spaces, quotes, non-ASCII), or,
    when no such path exists and it is quoted as in Hydra's grammar ('...' or "..."), the quoted path."""
    if not value.strip():
        raise UsageError("resume='' is not allowed: give the run directory to continue, resume=runs/<dir>")
    if not Path(value).exists() and len(value) >= 2 and value[0] == value[-1] and value[0] in "'\"":
        from hydra.core.override_parser.overrides_parser import OverridesParser

        try:
            return Path(str(OverridesParser.create().parse_override(f"resume={value}").value()))
        except Exception:  # not Hydra's quoting after all: the path as given (its error names it)
            pass
    return Path(value)


def split(path: Path, others: list[str]) -> tuple[list[str], bool]:
    """The overrides given beside resume= (only those that change no result) and whether other versions are
    allowed."""
    allow = [o for o in others if o.partition("=")[0] == ALLOW_VERSIONS]
    others = [o for o in others if o not in allow]
    allowed = False
    for o in allow:
        value = o.partition("=")[2].strip().lower()
        if value not in ("true", "false"):
            raise UsageError(f"{o} is not allowed: {ALLOW_VERSIONS}= takes true or false")
        allowed = value == "true"
    for o in others:
        key = o.partition("=")[0].lstrip("+~")
        if key.split(".")[0] not in RESUME_KEYS:
            raise UsageError(
                f"{o} is not allowed with resume=: the run keeps its own config ({path}/config.yaml); "
                "only workers=, eval=, render= and logger= may be given"
            )
    return others, allowed


def check_versions(path: Path, allowed: bool) -> None:
    """Refuse (one line) to continue a run under another mujoco or numpy than it started with, unless
    allowed."""
    changed = rundir.version_changes(path, versions.NUMERIC)
    if changed and not allowed:
        raise UsageError(
            f"{path} was started under other versions ({', '.join(changed)}): its remaining generations "
            "would "
            f"differ from an uninterrupted run; install the run's versions (make setup installs the lock) or "
            f"give {ALLOW_VERSIONS}=true to continue anyway"
        )


def run(plan, path: Path) -> int:
    """Continue the planned run in `path`; its exit code (a stop prints the command that continues it)."""
    from cone_mj.experiment.run import RunError, run_experiment
    from cone_mj.experiment.summary import format_summary
    from cone_mj.rundir.checkpoint import CheckpointError

    try:
        summary = run_experiment(plan, path, resume=True)
    except (CheckpointError, ValueError) as e:
        raise UsageError(str(e)) from None
    except RunError as e:
        return _error(str(e), 1)
    except KeyboardInterrupt as e:
        print("\n" + stopping.continue_line(e, path), file=sys.stderr)
        return stopping.code(e)
    print(format_summary(summary), flush=True)
    return 0
