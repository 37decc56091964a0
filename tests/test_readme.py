"""The README and the getting-started page, docs/index.md (issue 42): the README stays at most 150 lines,
keeps the parts the issue names, and links only to files that exist; every command line of their ```bash,
```sh and ```console blocks runs as written, at smoke scale where it would be long. Their ```python blocks
run in tests/test_docs_snippets.py (with every other page's)."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

from tests.test_docs_snippets import DOCS

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = [
    README,
    ROOT / "docs" / "index.md",
]  # in this order: the getting-started page reuses the README's runs
MAX_LINES = 150
SHELL_BLOCK = re.compile(r"^```(?:bash|sh|console)[ \t]*\n(.*?)^```", re.S | re.M)
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
# a run of the page's own protocol and overrides, cut to seconds (smoke's sizes and population scale)
SMOKE = [
    "workers=0",
    "render=false",
    "protocol.generations=1",
    "protocol.n_epochs=1",
    "protocol.iterations=20",
    "protocol.population_scale=0.05",
]
RESUME_SMOKE = SMOKE[:2]  # resume= takes only these: the sizes are the run's own


def command_lines(page: Path) -> list[tuple[str, list[str]]]:
    """(page:line, argv) of every command in the page's shell blocks: comments dropped, `\\` continuations
    joined, a console block's `$ ` lines only."""
    text = page.read_text()
    label = page.relative_to(ROOT) if page.is_relative_to(ROOT) else page.name
    out = []
    for m in SHELL_BLOCK.finditer(text):
        console = text[m.start() : m.start() + 10].startswith("```console")
        first = text[: m.start()].count("\n") + 2
        pending, start = "", first
        for i, line in enumerate(m.group(1).splitlines()):
            if console:
                if not line.startswith("$ ") and not pending:
                    continue
                line = line.removeprefix("$ ")
            if not pending:
                start = first + i
            if line.rstrip().endswith("\\"):
                pending += line.rstrip()[:-1] + " "
                continue
            argv = shlex.split(pending + line, comments=True)
            pending = ""
            if argv:
                out.append((f"{label}:{start}", argv))
    return out


def smoke(argv: list[str]) -> list[str]:
    """`cone-mj` arguments cut to seconds: SMOKE appended, so the page's protocol and every override it gives
    are checked and run, at smoke's sizes (resume= keeps its run's: workers=0 render=false only); in a sweep
    (-m) every comma list after the first is cut to its first value."""
    if any(a.startswith("resume=") for a in argv):
        return [*argv, *RESUME_SMOKE]
    if "-m" in argv:
        lists = [i for i, a in enumerate(argv) if "=" in a and "," in a.split("=", 1)[1]]
        argv = [a.split(",")[0] if i in lists[1:] else a for i, a in enumerate(argv)]
    return [*argv, *SMOKE]


def make_targets() -> set[str]:
    return set(re.findall(r"^([a-z][a-z-]*):", (ROOT / "Makefile").read_text(), re.M))


def extras() -> set[str]:
    return set(tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"])


def checked_or_run(where: str, argv: list[str], cwd: Path) -> None:
    """A `make` or `pip install` line is checked (its target or extra exists: CI runs make run and make test);
    cone-mj, cone-mj-report and `python -m` lines run in `cwd`."""
    name, args = argv[0], argv[1:]
    if name == "make":
        assert args[0] in make_targets(), f"{where}: make {args[0]} is no Makefile target"
        return
    if name == "pip":
        for spec in args[2:] if args[:2] == ["install", "-e"] else []:
            wanted = set(re.fullmatch(r"\.\[([a-z,-]+)\]", spec).group(1).split(","))
            assert wanted <= extras(), f"{where}: {spec} names no extra of pyproject.toml"
        assert args[:2] == ["install", "-e"], f"{where}: only `pip install -e '.[extra]'` lines are checked"
        return
    if name == "cone-mj":
        cmd = [sys.executable, "-m", "cone_mj", *smoke(args)]
    elif name == "cone-mj-report":
        cmd = [sys.executable, "-m", "cone_mj.report", *args]
    elif name == "python" and args[:1] == ["-m"]:
        cmd = [sys.executable, *args]
    else:
        raise AssertionError(f"{where}: {shlex.join(argv)}: give tests/test_readme.py a rule for it")
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "MPLBACKEND": "Agg"}
    done = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, f"{where}: {shlex.join(argv)} failed:\n{done.stderr[-2000:]}"


def test_the_readme_is_at_most_150_lines():
    lines = README.read_text().count("\n")
    assert lines <= MAX_LINES, f"README.md has {lines} lines: at most {MAX_LINES} (the rest goes to docs/)"


def test_the_readme_keeps_the_parts_the_issue_names():
    text = README.read_text()
    assert re.search(r"!\[[^\]]*\]\(docs/img/[^)]+\.png\)", text), "a capture picture"
    for part in (
        "make run",
        "make test",
        "cone_mj.load",
        "cone-mj -m",
        "cone_mj.Problem",
        "cone_mj.evo.Strategy",
    ):
        assert part in text, part
    for part in ("method=cmaes", "| method | IQM", "python -m cone_mj.analysis.leaderboard", "make docs"):
        assert part in text, part
    assert "(CITATION.cff)" in text and "(LICENSE)" in text and "Apache" in text


def test_the_python_blocks_of_both_pages_run_in_the_snippet_test():
    assert set(PAGES) <= set(DOCS)


def test_every_link_of_the_readme_is_a_file_that_exists():
    links = LINK.findall(README.read_text())
    assert len(links) >= 10
    local = [t.split("#")[0] for t in links if not re.match(r"[a-z]+:", t) and not t.startswith("#")]
    missing = [t for t in local if not (ROOT / t).exists()]
    assert missing == [], f"README.md links to files that do not exist: {missing}"


def test_smoke_cuts_a_sweep_to_its_first_list_and_keeps_resume_s_protocol():
    argv = ["-m", "method=cne,cone", "seed=0,1,2", "protocol=lab", "hydra.sweep.dir=runs/s"]
    assert (
        smoke(argv) == ["-m", "method=cne,cone", "seed=0", "protocol=lab", "hydra.sweep.dir=runs/s"] + SMOKE
    )
    assert smoke(["resume=runs/s"]) == ["resume=runs/s", "workers=0", "render=false"]
    assert not any(a.startswith("protocol=") for a in SMOKE)  # the page's protocol is the one that runs


def test_command_lines_drop_comments_and_join_continuations_and_console_output(tmp_path):
    page = tmp_path / "page.md"
    bash = "```bash\nmake run  # a comment\n\ncone-mj a=1 \\\n  'b=2 3'\n```\n"
    page.write_text(bash + "```console\n$ make test\nout\n```\n")
    assert command_lines(page) == [
        ("page.md:2", ["make", "run"]),
        ("page.md:4", ["cone-mj", "a=1", "b=2 3"]),
        ("page.md:8", ["make", "test"]),
    ]


def test_every_command_of_the_readme_and_getting_started_runs(tmp_path):
    seen, ran = set(), []
    for page in PAGES:
        for where, argv in command_lines(page):
            if tuple(argv) in seen:
                continue
            seen.add(tuple(argv))
            checked_or_run(where, argv, tmp_path)
            ran.append(argv[0])
    assert ran.count("cone-mj") >= 3 and "cone-mj-report" in ran and "make" in ran, ran


def test_the_changelog_s_top_entry_is_this_version_and_says_what_a_user_can_do():
    """CHANGELOG.md's first entry is the installed package's version (one version, one home)."""
    from importlib import metadata

    text = (ROOT / "CHANGELOG.md").read_text()
    entries = re.findall(r"^## (\S+)", text, flags=re.M)
    assert entries and entries[0] == metadata.version("cone_mj"), entries[:1]
    top = text.split("\n## ", 2)[1]
    assert top.count("\n- ") >= 3  # what a user can do now, item by item
