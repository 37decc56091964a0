"""Committing a campaign's collected run (`campaign_queue --commit`): its small files alone, in one commit whose
message gives its held-out figures, so a campaign whose machines do not outlive their sessions loses no finished
run to a session that ends before someone commits it."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from cone_mj import rundir
from cone_mj.core.checks import one_line
from cone_mj.core.progress import spoken


def repository(path: Path) -> Path | None:
    """The root of the git work tree holding `path`, None when it is in none."""
    out = subprocess.run(["git", "-C", str(path), "rev-parse", "--show-toplevel"], capture_output=True, text=True)
    return Path(out.stdout.strip()) if out.returncode == 0 and out.stdout.strip() else None


def message(campaign: str, experiment: str, run: Path) -> str:
    """'<campaign> campaign <experiment>: <run> collected (held-out capture 39.6 +- 39.86, 6 of 10 lifetimes;
    wall 1 h 26 min)', from the run's summary.json (what it lacks is left out)."""
    try:
        summary = json.loads((run / rundir.SUMMARY).read_text())
    except (OSError, ValueError):
        summary = {}
    figures = []
    test = summary.get("test") if isinstance(summary, dict) else None
    try:
        figures.append(f"held-out capture {test['capture_fitness']:.4g} +- {test['capture_fitness_sd']:.4g}, "
                       f"{test['lifetimes_with_capture']} of {test['lifetimes']} lifetimes")  # fmt: skip
    except (TypeError, KeyError, ValueError):
        pass
    wall = summary.get("wall_seconds") if isinstance(summary, dict) else None
    if isinstance(wall, int | float):
        figures.append(f"wall {spoken(wall)}")
    said = f" ({'; '.join(figures)})" if figures else ""
    return f"{campaign} campaign {experiment}: {run.name} collected{said}"


def commit(run: Path, text: str) -> str:
    """Commit the run's folder, and nothing else the index holds, with `text`; one line saying what happened (a
    failure, e.g. another git command holding the index, leaves the run collected for the person to commit)."""
    repo = repository(run)
    if repo is None:
        return f"{run}: not committed: it is in no git repository"
    try:
        path = str(run.resolve().relative_to(repo.resolve()))
        subprocess.run(["git", "-C", str(repo), "add", "--", path], check=True, capture_output=True, text=True)
        subprocess.run(["git", "-C", str(repo), "commit", "-q", "-m", text, "--", path], check=True,
                       capture_output=True, text=True)  # fmt: skip
        sha = subprocess.run(["git", "-C", str(repo), "rev-parse", "--short", "HEAD"], check=True,
                             capture_output=True, text=True).stdout.strip()  # fmt: skip
    except subprocess.CalledProcessError as e:
        return f"{run}: not committed: {one_line(e.stderr or e.stdout or e)}; commit it by hand"
    except (OSError, ValueError) as e:
        return f"{run}: not committed: {one_line(e)}; commit it by hand"
    return f"{run}: committed as {sha}"
