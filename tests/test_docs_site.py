"""The documentation site (mkdocs.yml, make docs): it builds with --strict; a broken link or an API name the
code no longer has fails the build; the reference lists exactly the public modules' `__all__`; without
mkdocs, `make docs` is one line saying how to install it; CITATION.cff carries the package's one version."""

import ast
import importlib
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from importlib import metadata
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
# the API pages and the module each documents
PAGES = {
    "api/cone_mj": "cone_mj",
    "api/env": "cone_mj.env",
    "api/gym": "cone_mj.env.gym",
    "api/vector": "cone_mj.env.vector",
    "api/pettingzoo": "cone_mj.env.pettingzoo",
    "api/evo": "cone_mj.evo",
    "api/report": "cone_mj.report",
    "api/analysis": "cone_mj.analysis.results",
}
INSTALL = "make docs needs the docs extra (mkdocs): run make setup, or pip install -e '.[docs]'"


def mkdocs_build(site: Path, config: str | None = None) -> subprocess.CompletedProcess:
    """`mkdocs build --strict` of mkdocs.yml (or of `config`, read from stdin, paths from the repository)."""
    for module in ("mkdocs", "material", "mkdocstrings_handlers.python"):
        pytest.importorskip(module, reason="the docs extra is not installed (make setup installs it)")
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "mkdocs",
            "build",
            "--strict",
            "-f",
            "-" if config else "mkdocs.yml",
            "-d",
            site,
        ],
        cwd=ROOT,
        input=config,
        capture_output=True,
        text=True,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
        timeout=300,
    )


def config_with(docs_dir: Path, **changes) -> str:
    """mkdocs.yml with its docs in `docs_dir` (and other keys changed), as text."""
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    return yaml.safe_dump({**config, "docs_dir": str(docs_dir), **changes})


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("docs") / "site"
    res = mkdocs_build(out)
    assert res.returncode == 0, res.stderr[-3000:]
    assert "WARNING" not in res.stderr and "ERROR" not in res.stderr, res.stderr[-3000:]
    return out


class Headings(HTMLParser):
    """The ids of the h2 headings mkdocstrings (and the hook) write for each documented object."""

    def __init__(self):
        super().__init__()
        self.ids: list[str] = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "h2" and "doc-heading" in (attrs.get("class") or "").split():
            self.ids.append(attrs["id"])


def test_the_site_builds_with_strict_and_has_every_page(site):
    for page in ["index", "world/index", "algorithms/index", "api/index", *(f"{p}/index" for p in PAGES)]:
        assert (site / f"{page}.html").is_file(), page
    # docs/results/ is data: built and link-checked (its README.md is a folder's index), left out of the nav
    assert (site / "results" / "leaderboard" / "index.html").is_file()


@pytest.mark.parametrize("page", sorted(PAGES))
def test_the_reference_lists_exactly_the_public_names(site, page):
    module = importlib.import_module(PAGES[page])
    public = module.__all__
    parser = Headings()
    parser.feed((site / page / "index.html").read_text())
    names = [heading.rpartition(".")[2] for heading in parser.ids]
    assert sorted(names) == sorted(public) and len(set(names)) == len(names)


def test_a_broken_link_fails_the_build(tmp_path):
    docs = tmp_path / "docs"
    shutil.copytree(ROOT / "docs", docs)
    with (docs / "world.md").open("a") as page:
        page.write("\nSee [the old arena page](arena-gone.md).\n")
    res = mkdocs_build(tmp_path / "site", config_with(docs))
    assert res.returncode != 0
    line = "WARNING -  Doc file 'world.md' contains a link 'arena-gone.md', but the target is not found"
    assert line in res.stderr and res.stderr.count("WARNING") == 1, res.stderr[-2000:]


def test_a_name_the_code_no_longer_has_fails_the_build(tmp_path):
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "index.md").write_text("# gone\n\n::: cone_mj.evo.NoSuchMethod\n")
    res = mkdocs_build(tmp_path / "site", config_with(docs, nav=["index.md"]))
    assert res.returncode != 0 and "cone_mj.evo.NoSuchMethod" in res.stderr, res.stderr[-2000:]


def test_the_hook_refuses_a_module_without_all_and_sees_guarded_imports():
    docs_api = pytest.importorskip(
        "docs_api", reason="the docs extra is not installed (make setup installs it)"
    )
    with pytest.raises(
        docs_api.PluginError, match=r"^::: public cone_mj.__main__: the module has no __all__ to list$"
    ):
        docs_api.public_names("cone_mj.__main__")
    names, static = docs_api.public_names("cone_mj.evo")
    assert (
        "ALGORITHMS" in names and "ALGORITHMS" not in static and "CCGA" in static
    )  # __getattr__'s, imported
    gym = ast.parse((ROOT / "cone_mj" / "env" / "gym.py").read_text()).body
    assert {"gymnasium", "spaces", "ResetNeeded", "PursuitGymEnv"} <= docs_api.bound(
        gym
    )  # `with needs(...):`


def test_a_name_bound_over_a_submodule_is_documented_as_the_name_s_object():
    """cone_mj.evo.specialization is the function imported over the module of that name: the reference shows
    the function, not the module's internal names."""
    docs_api = pytest.importorskip(
        "docs_api", reason="the docs extra is not installed (make setup installs it)"
    )
    page = docs_api.expand("::: public cone_mj.evo")
    assert "::: cone_mj.evo.specialization.specialization\n" in page
    assert "::: cone_mj.evo.specialization\n" not in page + "\n"
    assert "::: cone_mj.evo.CCGA" in page


def test_make_docs_builds_strict_without_hiding_the_warnings():
    """--quiet hides the warnings that --strict counts, so `make docs` would pass a broken link."""
    recipe = re.search(r"^docs:.*\n((?:\t.*\n)+)", (ROOT / "Makefile").read_text(), flags=re.M)
    build = [line for line in recipe[1].splitlines() if "mkdocs build" in line]
    assert build and "--strict" in build[0] and "--quiet" not in build[0] and " -q" not in build[0], build


@pytest.mark.parametrize("python", ["missing", "without-site-packages"])
def test_make_docs_without_mkdocs_is_one_line(tmp_path, python):
    venv = tmp_path / "venv"  # a venv make has not set up: its stamp is taken as made (-o), nothing installs
    py = str(venv / "bin" / "python") if python == "missing" else f"{sys.executable} -S"
    res = subprocess.run(
        [
            "make",
            "--no-print-directory",
            "docs",
            f"VENV={venv}",
            f"PY={py}",
            "-o",
            f"{venv}/.installed-stamp",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode != 0 and res.stdout == "", res.stdout
    assert res.stderr.count("\n") == 1 and INSTALL in res.stderr, res.stderr


def test_citation_cff_parses_and_carries_the_package_version():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["title"] == "cone_mj" and cff["license"] == "Apache-2.0"
    assert cff["version"] == metadata.version("cone_mj")
    assert cff["authors"] == [{"name": "The cone_mj developers"}]
    paper = cff["references"][0]
    assert [a["family-names"] for a in paper["authors"]] == ["Nitschke", "Schut", "Eiben"]
    assert paper["journal"] == "Genetic Programming and Evolvable Machines" and paper["year"] == 2012


def test_the_version_is_written_only_in_pyproject_and_citation():
    """The version lives in pyproject.toml (read through importlib.metadata) and CITATION.cff (checked equal
    above); recorded runs (json, docs/results) keep the version they ran under, the lock other packages'."""
    version = metadata.version("cone_mj")
    files = subprocess.run(
        ["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True, check=True
    ).stdout.split()
    recorded = ("docs/results/", "tests/golden/", "benchmarks/results/", "lock/")
    pattern = re.compile(rf"(?<![\w.]){re.escape(version)}(?![\w.])")
    found = sorted(
        f
        for f in files
        if not f.startswith(recorded)
        and f != "CHANGELOG.md"  # a changelog names each release
        and (ROOT / f).is_file()
        and (ROOT / f).suffix in {".py", ".md", ".toml", ".cff", ".yaml", ".yml", ".cfg", ".txt", ".in", ""}
        and pattern.search((ROOT / f).read_text(errors="ignore"))
    )
    assert found == ["CITATION.cff", "pyproject.toml"]
