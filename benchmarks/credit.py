"""How repeatable a genotype's credit is, per method and credit rule (issue 37; SPEC §12).

    python benchmarks/credit.py [--methods cne ccga mesp cone] [--rounds 2] [--from RUN_DIR ...] [--append]
                                [overrides ...]

A generation's genotypes are evaluated in `--rounds` independent rounds (fresh random partners, the
generation's own start positions: lab shares one set per generation), and each rule's credit is read from
the same evaluations (the rules differ in what they average, not in what they evaluate): the Spearman rank
correlation of the credit between two rounds (the mean over round pairs) and the one-way ICC(1) over the
rounds. Generation 0 is each method's fresh population at the protocol (default lab, team type 2, seed 0);
`--from RUN_DIR` adds the population in a run directory's checkpoint (e.g. a lab run copied at generation 25
or 50), scored under its own config. CNE has one credit (its own homogeneous team). Only the phase the
credit comes from is evaluated; CONE's elite evaluation, which overwrites the elites' credit afterwards, is
left out. Writes benchmarks/results/credit.json (--out) and prints a markdown table.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from pathlib import Path

import numpy as np

OUT = Path(__file__).parent / "results" / "credit.json"
METHODS = ("cne", "ccga", "mesp", "cone")
ROUND_SEED = 37  # the partner draws of round r come from default_rng([ROUND_SEED, r])
TINY = [
    "protocol=smoke",
    "protocol.iterations=20",
    "protocol.n_epochs=1",
    "protocol.population_scale=0.1",
    "protocol.approach_weight=0.3",
    "protocol.approach_rule=closest_k",
]


class Parser(argparse.ArgumentParser):
    """argparse with every error on one line."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def icc1(x: np.ndarray) -> float:
    """One-way random-effects ICC(1) of x (subjects, k rounds): (MSB - MSW) / (MSB + (k - 1) MSW)."""
    n, k = x.shape
    grand = x.mean()
    msb = k * ((x.mean(axis=1) - grand) ** 2).sum() / (n - 1)
    msw = ((x - x.mean(axis=1, keepdims=True)) ** 2).sum() / (n * (k - 1))
    return float((msb - msw) / (msb + (k - 1) * msw)) if msb + (k - 1) * msw > 0 else float("nan")


def spearman(a: np.ndarray, b: np.ndarray) -> float:
    from scipy.stats import spearmanr

    if np.ptp(a) == 0 or np.ptp(b) == 0:
        return float("nan")
    return float(spearmanr(a, b).statistic)


def rules_of(method: str) -> tuple[str, ...]:
    from cone_mj.evo.credit import CREDIT
    from cone_mj.evo.registry import get

    return CREDIT if "credit" in {f for f in get(method).Params.__dataclass_fields__} else ("own team",)


def source_setups(methods, overrides, runs):
    """(label, generation, Setup, state_dict or None) for each fresh method and each run directory's
    checkpoint."""
    from cone_mj import rundir
    from cone_mj.experiment.cli import validate
    from cone_mj.resolve.setup import setup
    from cone_mj.rundir import checkpoint

    for name in methods:
        yield name, 0, validate(["protocol=lab", f"method={name}", "seed=0", *overrides])[1], None
    for run in runs:
        loaded = checkpoint.load(Path(run) / "checkpoint")
        if loaded is None:
            raise SystemExit(f"credit.py: --from {run} is not allowed: it has no checkpoint")
        state, _ = loaded
        yield f"{Path(run).name}", int(state["generation"]), setup(rundir.read_config(Path(run))), state


def credits(plan, state, rules, rounds, evaluate):
    """rule -> (genotypes, rounds) credit from `rounds` phase-0 evaluations shared by every rule."""
    from cone_mj.evo.registry import make_method

    out = {rule: [] for rule in rules}
    for r in range(rounds):
        shared = None
        for rule in rules:
            params = (
                dict(plan.method_params) if rule == "own team" else {**plan.method_params, "credit": rule}
            )
            m = make_method(plan.method, seed=plan.seed, **params)
            if state is not None:
                m.load_state_dict(
                    {
                        **state,
                        "params": {**state["params"], **({} if rule == "own team" else {"credit": rule})},
                    }
                )
            m.state.rng = np.random.default_rng([ROUND_SEED, r])
            req = m.ask_batch()
            if shared is None:
                shared = (req.teams, evaluate(req.teams, req.seeds))
            elif not np.array_equal(shared[0], req.teams):
                raise RuntimeError("the rules drew different partners in one round")
            m.tell_batch(shared[1])
            out[rule].append(np.asarray(m.state.fitness, dtype=float).ravel().copy())
    return {rule: np.stack(v, axis=1) for rule, v in out.items()}


def main(argv=None) -> dict:
    ap = Parser(prog="credit.py", description=__doc__.splitlines()[0])
    ap.add_argument(
        "--methods",
        nargs="*",
        default=list(METHODS),
        choices=METHODS,
        help="fresh populations (generation 0); none with --from: only the run directories",
    )
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--from", dest="runs", nargs="*", default=[], help="run directories with a checkpoint")
    ap.add_argument("--tiny", action="store_true", help="smoke scale (the test)")
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument(
        "--append", action="store_true", help="keep --out's other rows (same population: replaced)"
    )
    ap.add_argument("overrides", nargs="*", help="config overrides for the fresh populations (e.g. seed=1)")
    args = ap.parse_args(argv)
    if args.rounds < 2:
        ap.error(f"--rounds {args.rounds} is not allowed: at least 2")
    overrides = [*(TINY if args.tiny else []), *args.overrides]
    rows = []
    for label, generation, plan, state in source_setups(args.methods, overrides, args.runs):
        ev, t0 = plan.factory(), time.perf_counter()
        table = credits(plan, state, rules_of(plan.method), args.rounds, ev.evaluate)
        seconds = time.perf_counter() - t0
        for rule, x in table.items():
            pairs = [spearman(x[:, a], x[:, b]) for a, b in itertools.combinations(range(x.shape[1]), 2)]
            rows.append(
                {
                    "source": label,
                    "method": plan.method,
                    "generation": generation,
                    "credit": rule,
                    "genotypes": int(x.shape[0]),
                    "rounds": int(x.shape[1]),
                    "spearman": float(np.mean(pairs)),
                    "icc": icc1(x),
                    "mean_credit": float(x.mean()),
                    "seconds": seconds,
                }
            )
            print(
                f"credit.py: {label} g{generation} {rule}: spearman {rows[-1]['spearman']:.3f}, "
                f"ICC {rows[-1]['icc']:.3f} ({seconds:.0f} s)",
                file=sys.stderr,
                flush=True,
            )
    if args.append and args.out.is_file():
        mine = {(r["source"], r["generation"], r["credit"]) for r in rows}
        kept = [
            r
            for r in json.loads(args.out.read_text())["rows"]
            if (r["source"], r["generation"], r["credit"]) not in mine
        ]
        rows = kept + rows
    result = {"rounds": args.rounds, "overrides": overrides, "round_seed": ROUND_SEED, "rows": rows}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    print("| population | generation | method | credit | genotypes | Spearman (2 rounds) | ICC(1) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['source']} | {r['generation']} | {r['method']} | {r['credit']} | {r['genotypes']} | "
            f"{r['spearman']:.2f} | {r['icc']:.2f} |"
        )
    return result


if __name__ == "__main__":
    main()
