"""Which of numpy's run-time SIMD kernels change cone_mj's numbers on this CPU (docs/reproducibility.md).

    python benchmarks/simd_kernels.py [--out benchmarks/results/simd_kernels.json] [--no-golden]

numpy picks a kernel per CPU at run time (`np.show_runtime()`: its baseline and the groups it `found`). For
the build's baseline and each dispatch group it found, a child process (`NPY_DISABLE_CPU_FEATURES` holding
numpy below that group) hashes the output of the functions cone_mj calls, float64 and float32, on fixed
inputs; a function whose bits differ from the full-dispatch run's is a kernel that moves results between CPUs.
With the golden run (tests/test_golden.py, planar) it then runs that short run under each setting twice: with
numpy's tanh, and with tanh written as (1 - e) / (1 + e), e = exp(-2|x|), which uses no tanh kernel. If the
rows agree across settings only in the second case, tanh is the kernel that moves them.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from cone_mj.core.versions import cpu_model, numpy_simd

OUT = Path(__file__).parent / "results" / "simd_kernels.json"
ROOT = Path(__file__).resolve().parents[1]

PROBE = r"""
import hashlib, json, numpy as np
rng = np.random.default_rng(0)
x, y = rng.normal(size=(2, 100_003)) * 3
v, w = rng.normal(size=(1000, 37)), rng.normal(size=(37, 23))
out = {}
for dt in (np.float64, np.float32):
    a, b, m, n = x.astype(dt), y.astype(dt), v.astype(dt), w.astype(dt)
    fns = {"tanh": lambda: np.tanh(a), "exp": lambda: np.exp(a), "log": lambda: np.log(np.abs(a) + 1),
           "sin": lambda: np.sin(a), "cos": lambda: np.cos(a), "tan": lambda: np.tan(a),
           "arctan2": lambda: np.arctan2(a, b), "hypot": lambda: np.hypot(a, b),
           "sqrt": lambda: np.sqrt(np.abs(a)), "power": lambda: np.abs(a) ** 1.5,
           "divide": lambda: a / (np.abs(b) + 1), "clip": lambda: np.clip(a, -1, 1),
           "maximum": lambda: np.maximum(a, b), "sum": lambda: np.sum(a), "mean": lambda: np.mean(a),
           "std": lambda: np.std(a), "cumsum": lambda: np.cumsum(a), "median": lambda: np.median(a),
           "matmul": lambda: m @ n, "einsum": lambda: np.einsum("ij,jk->ik", m, n),
           "norm": lambda: np.linalg.norm(np.stack([a, b]), axis=0)}
    for k, f in fns.items():
        out[f"{k}/{np.dtype(dt).name}"] = hashlib.sha1(np.ascontiguousarray(f()).tobytes()).hexdigest()[:12]
print(json.dumps(out))
"""

GOLDEN = r"""
import json, pathlib, sys, tempfile
import numpy as np
if sys.argv[1] == "portable":
    _exp = np.exp
    def _tanh(x, out=None):
        e = _exp(-2.0 * np.abs(np.asarray(x)))
        r = np.copysign((1.0 - e) / (1.0 + e), x)
        if out is None:
            return r
        out[...] = r
        return out
    np.tanh = _tanh  # cone_mj looks np.tanh up at each call
sys.path.insert(0, str(pathlib.Path(sys.argv[2]) / "tests"))
import test_golden as g
with tempfile.TemporaryDirectory() as t:
    print(json.dumps(g._rows(g._run("planar", pathlib.Path(t)))))
"""


def _child(code: str, disable: str, *args: str) -> str:
    env = dict(os.environ, NPY_DISABLE_CPU_FEATURES=disable)
    done = subprocess.run(
        [sys.executable, "-c", code, *args], env=env, capture_output=True, text=True, cwd=ROOT
    )
    if done.returncode:
        sys.exit(
            f"simd_kernels: the child with NPY_DISABLE_CPU_FEATURES={disable!r} failed: "
            f"{done.stderr.strip().splitlines()[-1:]}"
        )
    return done.stdout.strip().splitlines()[-1]


def settings() -> dict[str, str]:
    """Setting name -> NPY_DISABLE_CPU_FEATURES: full dispatch, then numpy held below each group it found here
    (disabling a group disables the ones above it too, so each setting names them all)."""
    found = (numpy_simd() or "").split()
    out = {"full dispatch": ""}
    for i in range(len(found)):
        out[f"without {' '.join(found[i:])}"] = " ".join(found[i:])
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=OUT)
    p.add_argument("--no-golden", action="store_true", help="only the kernel hashes (seconds, not a minute)")
    args = p.parse_args(argv)
    import numpy as np
    from numpy._core._multiarray_umath import __cpu_baseline__

    cpu, plan = cpu_model(), settings()
    result: dict = {
        "cpu": cpu,
        "numpy": np.__version__,
        "numpy_baseline": list(__cpu_baseline__),
        "settings": {},
    }
    hashes = {name: json.loads(_child(PROBE, dis)) for name, dis in plan.items()}
    full = hashes["full dispatch"]
    for name, dis in plan.items():
        row = {
            "NPY_DISABLE_CPU_FEATURES": dis,
            "kernels_differing": [k for k in full if hashes[name][k] != full[k]],
        }
        if not args.no_golden:
            for tanh in ("numpy", "portable"):
                row[f"golden_rows_{tanh}_tanh"] = _child(GOLDEN, dis, tanh, str(ROOT))
        result["settings"][name] = row
    if not args.no_golden:
        for tanh in ("numpy", "portable"):
            rows = {r.pop(f"golden_rows_{tanh}_tanh") for r in result["settings"].values()}
            result[f"golden_run_same_across_settings_with_{tanh}_tanh"] = len(rows) == 1
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    print(f"{cpu}, numpy {np.__version__}")
    for name, row in result["settings"].items():
        print(
            f"  {name:28} kernels differing from full dispatch: "
            f"{', '.join(row['kernels_differing']) or 'none'}"
        )
    for k in ("numpy", "portable"):
        if f"golden_run_same_across_settings_with_{k}_tanh" in result:
            print(
                f"  golden run identical across the settings with {k} tanh: "
                f"{result[f'golden_run_same_across_settings_with_{k}_tanh']}"
            )
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
