"""Every ```python block of README.md and docs/*.md runs, and so does every example under examples/ (issue
36): documented code that cannot drift. Each block runs in a fresh namespace in a temporary working directory,
at smoke scale: the sizes it names (`generations=`, `n_epochs=`, `iterations=`, `num_envs=`) are cut to
SMOKE's (the text of the docs keeps the real ones). A block whose first line is `# not run: <why>` is skipped;
keep such marks for code that cannot run on a CPU in seconds. A block that reads a sweep directory gets a
smoke sweep there (SWEEPS). Each example runs as `python examples/NAME.py --smoke` (its smallest scale,
seconds) in a temporary directory, skipped when a module its REQUIRES names is not installed."""

from __future__ import annotations

import ast
import importlib.util
import os
import re
import subprocess
import sys
import types
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
SMOKE = {"generations": 1, "n_epochs": 1, "iterations": 20, "num_envs": 4}  # the most a block's sizes may be
SKIP = re.compile(r"#\s*not run:\s*(\S.*)")
MAX_SKIPPED = 2  # `# not run:` marks stay rare
# sweep directories the read-side blocks name -> the smoke sweep made there (its jobs: 0_cne_..., 1_cone_...)
SWEEPS = {"runs/multirun/20261214-210522": ["method=cne,cone"]}
SWEEP_SMOKE = [
    "protocol=smoke",
    "workers=0",
    "render=false",
    "protocol.generations=2",
    "protocol.iterations=20",
]


def blocks() -> list[tuple[str, str]]:
    """(doc:line, code) of every ```python block."""
    out = []
    for doc in DOCS:
        text = doc.read_text()
        for m in re.finditer(r"^```python[ \t]*\n(.*?)^```", text, re.S | re.M):
            line = text[: m.start()].count("\n") + 1
            out.append((f"{doc.relative_to(ROOT)}:{line}", m.group(1)))
    return out


BLOCKS = blocks()


def smoke_scale(code: str) -> str:
    """The block with every size it names cut to SMOKE's (a literal `name=N` above SMOKE[name])."""

    def cut(m):
        return f"{m.group(1)}={min(int(m.group(2).replace('_', '')), SMOKE[m.group(1)])}"

    return re.sub(rf"\b({'|'.join(SMOKE)})=([0-9][0-9_]*)\b", cut, code)


def test_there_are_blocks_and_few_are_skipped():
    assert len(BLOCKS) >= 10
    skipped = [where for where, code in BLOCKS if SKIP.match(code.lstrip())]
    assert len(skipped) <= MAX_SKIPPED, f"`# not run:` marks must stay rare: {skipped}"


def test_smoke_scale_cuts_the_sizes_only():
    code = 'train(m, pool, generations=500); make("p", n_epochs=10, iterations=1_000, num_envs=256, seed=10)'
    assert (
        smoke_scale(code)
        == 'train(m, pool, generations=1); make("p", n_epochs=1, iterations=20, num_envs=4, seed=10)'
    )
    assert smoke_scale("iterations=5") == "iterations=5"


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory) -> Path:
    """A working directory holding the smoke sweeps SWEEPS names (made once, copied per block that reads
    them)."""
    where = tmp_path_factory.mktemp("docs_sweeps")
    for path, overrides in SWEEPS.items():
        done = subprocess.run(
            [sys.executable, "-m", "cone_mj", "-m", *overrides, *SWEEP_SMOKE, f"hydra.sweep.dir={path}"],
            cwd=where,
            capture_output=True,
            text=True,
            timeout=600,
        )
        assert done.returncode == 0, done.stderr
    return where


@pytest.mark.parametrize("where,code", BLOCKS, ids=[w for w, _ in BLOCKS])
def test_the_block_runs(where, code, tmp_path, monkeypatch, request):
    mark = SKIP.match(code.lstrip())
    if mark:
        pytest.skip(f"{where}: not run: {mark.group(1)}")
    named = [path for path in SWEEPS if path in code]
    if named:
        import shutil

        source = request.getfixturevalue("sweeps")
        for path in named:
            shutil.copytree(source / path, tmp_path / path, symlinks=True)
    assert not re.findall(r"""["'](runs/multirun/[^"'/]+)""", code) or named, (
        f"{where}: add its sweep to SWEEPS"
    )
    monkeypatch.chdir(tmp_path)
    # a real module: dataclasses look their own up
    module = types.ModuleType(f"docs_block_{abs(hash(where))}")
    monkeypatch.setitem(sys.modules, module.__name__, module)
    exec(compile(smoke_scale(code), where, "exec"), module.__dict__)  # the docs' own code


def requires(example: Path) -> tuple[str, ...]:
    """The modules an example names in its module-level REQUIRES (beyond cone_mj's own dependencies)."""
    for node in ast.parse(example.read_text()).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "REQUIRES" for t in node.targets):
            return tuple(ast.literal_eval(node.value))
    return ()


def test_every_example_has_a_smoke_flag():
    assert EXAMPLES
    for example in EXAMPLES:
        assert "--smoke" in example.read_text(), (
            f"{example.name}: give it --smoke (its smallest scale, seconds)"
        )


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.name for e in EXAMPLES])
def test_the_example_runs_at_its_smallest_scale_and_writes_under_runs(example, tmp_path):
    missing = [m for m in requires(example) if importlib.util.find_spec(m) is None]
    if missing:
        pytest.skip(f"{example.name} needs {', '.join(missing)} (not installed)")
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [sys.executable, str(example), "--smoke"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    written = [p.relative_to(tmp_path) for p in tmp_path.rglob("*") if p.is_file()]
    assert written and all(p.parts[0] == "runs" for p in written), written  # examples write under runs/


def test_examples_default_to_runs_not_the_committed_docs():
    """No example's default output is under docs/ (examples/ppo_validation1.py rewrote docs/img/ by
    default)."""
    for example in EXAMPLES:
        for node in ast.walk(ast.parse(example.read_text())):
            if (
                isinstance(node, ast.keyword)
                and node.arg == "default"
                and isinstance(node.value, ast.Constant)
            ):
                value = node.value.value
                assert not (isinstance(value, str) and value.startswith("docs/")), f"{example.name}: {value}"
