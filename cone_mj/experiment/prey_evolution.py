"""Evolve the prey's 8-5-2 net with CONE against two heuristic predators (paper Sect. 3.5.1).

    python -m cone_mj.experiment.prey_evolution --generations 100 --workers 2 --out assets/prey

One population of 5 sub-populations (one per hidden neuron, 10 genes each);
fitness = iterations of an epoch in which the prey was not captured
(immobilized by both predators), averaged over the epochs of a lifetime.
Writes <out>/evolved_prey.npz (w_hidden (5, 8), w_out (2, 5)) and
<out>/evolved_prey.json (command, configuration, seed, per-generation
history, and the evasion figures on held-out epochs against the Braitenberg
prey on the same seeds).
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from pathlib import Path

import numpy as np

from cone_mj.control.nets import N_IR, PREY_HIDDEN, PREY_NEURON_GENES, PreyNet
from cone_mj.core import messages


def evasion(genome_or_name, factory, seeds: np.ndarray, n_epochs: int) -> float:
    """Share of iterations the prey is free against heuristic predators, over held-out epochs."""
    from cone_mj.control import HeuristicPredator
    from cone_mj.control.prey import make_prey
    from cone_mj.evaluate.rollout import run_epochs
    from cone_mj.world.world import World

    task = factory.spec()
    prey = (
        make_prey(genome_or_name) if isinstance(genome_or_name, str) else PreyNet.from_genomes(genome_or_name)
    )
    s = np.repeat(np.asarray(seeds, np.uint64), n_epochs)
    e = np.tile(np.arange(n_epochs), len(seeds))
    res = run_epochs(World(task.world), task, HeuristicPredator(), prey, s, e)
    return float(1.0 - res.capture.sum() / (len(s) * task.iterations))


def _readme(meta: dict) -> str:
    """A human-readable card for the shipped weights, from the run's metadata."""
    ev, cfg = meta["evasion"], meta["config"]
    title = (
        f"Evasion on {ev['held_out_lifetimes']} held-out lifetimes "
        f"({ev['epochs_per_lifetime']} epochs each), same seeds for both prey"
    )
    return f"""# The evolved prey

`evolved_prey.npz` holds the prey controller of the paper's Sect. 3.5.1: a
feed-forward net {N_IR} IR -> {PREY_HIDDEN} sigmoid -> 2 sigmoid, no biases
(`w_hidden` ({PREY_HIDDEN}, {N_IR}), `w_out` (2, {PREY_HIDDEN})). It is the environment's default prey
(`prey="evolved"`).

Made by

    {meta["command"]}

(seed {cfg["seed"]}, {meta["wall_seconds"] / 60:.0f} min on {cfg["workers"] or "all"} workers): CONE with
one population of {cfg["population"]} neuron genotypes in {PREY_HIDDEN} sub-populations,
{cfg["generations"]} generations, lifetimes of {cfg["epochs"]} epochs x {cfg["iterations"]} iterations,
against two heuristic predators
({meta["task"]}, capture = {meta["rule"]} by k = {meta["k"]}) in a {cfg["arena_side"]} m arena. Fitness =
iterations free (not captured). The last {cfg["select_last"]} generations' best controllers were compared
on {cfg["select_seeds"]} common lifetimes; generation {meta["chosen_generation"]}'s won
({meta["chosen_selection_fitness"]:.1f} of {cfg["iterations"]} iterations free).

## {title}

| prey | share of iterations free |
|---|---|
| evolved | {ev["evolved_free_share"]:.3f} |
| Braitenberg | {ev["braitenberg_free_share"]:.3f} |

`evolved_prey.json` has the full configuration, the per-generation history
and these figures; `evolved_prey.progress.jsonl` the generations as they ended.
"""


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m cone_mj.experiment.prey_evolution", description=__doc__.splitlines()[0]
    )
    p.add_argument("--generations", type=int, default=100)
    p.add_argument(
        "--population", type=int, default=100, help="genotypes in the one population (5 sub-populations)"
    )
    p.add_argument("--epochs", type=int, default=10, help="epochs per lifetime")
    p.add_argument("--iterations", type=int, default=500, help="iterations per epoch")
    p.add_argument("--arena-side", type=float, default=1.0)
    p.add_argument("--team-type", type=int, default=1, help="one-prey team type: 1 = two heuristic predators")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=None, help="evaluation processes (default: one per core)")
    p.add_argument(
        "--select-last", type=int, default=10, help="candidates: best team of each of the last N generations"
    )
    p.add_argument(
        "--select-seeds", type=int, default=10, help="lifetimes on which the candidates are compared"
    )
    p.add_argument("--test-seeds", type=int, default=30, help="held-out lifetimes for the evasion figures")
    p.add_argument("--out", default="assets/prey")
    args = p.parse_args(argv)

    from cone_mj.core.seeds import PREY_SELECT_SALT, PREY_TEST_SALT, salted_seeds
    from cone_mj.evaluate.factory import EvaluatorFactory
    from cone_mj.evaluate.pools.local import EvaluationPool
    from cone_mj.evo import make_method
    from cone_mj.evo.trainer import train

    try:
        factory = EvaluatorFactory.make(
            "pursuit",
            team_type=args.team_type,
            n_epochs=args.epochs,
            kind="prey",
            arena_side=args.arena_side,
            iterations=args.iterations,
        )
        method = make_method(
            "cone",
            seed=args.seed,
            n_predators=1,
            population_size=args.population,
            hidden_units=PREY_HIDDEN,
            neuron_genes=PREY_NEURON_GENES,
        )
    except ValueError as e:
        messages.error(str(e), "prey_evolution")
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    progress = out / "evolved_prey.progress.jsonl"
    started = time.time()

    def log(record, _method):
        row = {
            k: record[k]
            for k in (
                "generation",
                "best_fitness",
                "mean_fitness",
                "evaluations",
                "evals_per_second",
                "seconds",
            )
            if k in record
        }
        with progress.open("a") as f:
            f.write(json.dumps(row) + "\n")
        print(
            f"gen {row['generation']:4d}  best {row['best_fitness']:7.1f}  mean {row['mean_fitness']:7.1f}  "
            f"{row.get('evals_per_second', 0):6.1f} evals/s  {time.time() - started:7.0f} s",
            flush=True,
        )

    progress.write_text("")
    candidates = []

    def keep(record, method_):
        log(record, method_)
        candidates.append(method_.state.best_team[0].copy())
        del candidates[: -args.select_last]

    with EvaluationPool(factory, n_workers=args.workers) as pool:
        result = train(method, pool, args.generations, callback=keep)
        # a generation's best is a noisy estimate: compare the last candidates on common lifetimes
        select = salted_seeds(args.seed, PREY_SELECT_SALT, args.select_seeds)
        cand = np.stack(candidates)
        scores = (
            pool.evaluate(np.repeat(cand[:, None], args.select_seeds, axis=0), np.tile(select, len(cand)))
            .team_fitness.reshape(len(cand), -1)
            .mean(axis=1)
        )
    chosen = int(np.argmax(scores))
    genome = cand[chosen]
    test = salted_seeds(args.seed, PREY_TEST_SALT, args.test_seeds)
    figures = {
        "held_out_lifetimes": args.test_seeds,
        "epochs_per_lifetime": args.epochs,
        "evolved_free_share": evasion(genome, factory, test, args.epochs),
        "braitenberg_free_share": evasion("braitenberg", factory, test, args.epochs),
    }
    net = PreyNet.from_genomes(genome)
    np.savez(out / "evolved_prey.npz", w_hidden=net.w_hidden, w_out=net.w_out)
    meta = {
        "command": "python -m cone_mj.experiment.prey_evolution "
        + shlex.join(argv if argv is not None else sys.argv[1:]),
        "config": vars(args),
        "method": "cone",
        "layout": {"hidden_units": PREY_HIDDEN, "neuron_genes": PREY_NEURON_GENES},
        "task": factory.spec().name,
        "rule": factory.spec().rule,
        "k": factory.spec().k,
        "chosen_generation": args.generations - len(cand) + chosen,
        "chosen_selection_fitness": float(scores[chosen]),
        "selection_fitness_of_candidates": [float(x) for x in scores],
        "best_fitness": result.best_fitness,
        "best_generation": result.best_generation,
        "evaluations": result.evaluations,
        "wall_seconds": time.time() - started,
        "evasion": figures,
        "history": [
            {k: r[k] for k in ("generation", "best_fitness", "mean_fitness") if k in r}
            for r in result.history
        ],
    }
    (out / "evolved_prey.json").write_text(json.dumps(meta, indent=2, default=float) + "\n")
    (out / "README.md").write_text(_readme(meta))
    print(
        f"evolved prey free {figures['evolved_free_share']:.3f} of iterations vs Braitenberg "
        f"{figures['braitenberg_free_share']:.3f} on {args.test_seeds} held-out lifetimes; wrote {out}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
