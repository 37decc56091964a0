"""Baselines beside every method (SPEC §11): the heuristic team and random teams on a run's held-out
lifetimes.

The heuristic team is every predator the hand-written chaser (`HeuristicPredator`); a random team is fresh
random genotypes drawn from the run's initial gene range. Both are scored exactly as summary.json's `test`
scores the run's best team: the same evaluation seeds (`heldout_seeds(run seed)`), so the same start
positions and noise, the same epochs, task, prey and physics. A method that does not beat the heuristic team
has learned nothing a hand-written chaser lacks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cone_mj.analysis.identity import METHOD_PARAMS, RESULT_COLUMNS

BASELINES = ("heuristic", "random")


def heldout(setup, lifetimes: int | None = None) -> np.ndarray:
    """The evaluation seeds of a run's held-out test."""
    from cone_mj.core.seeds import TEST_LIFETIMES, heldout_seeds

    return heldout_seeds(setup.seed, lifetimes or TEST_LIFETIMES)


def init_range(setup) -> tuple[float, float]:
    """The run's initial gene range (method.params / protocol.method_params, else the method's default)."""
    p = setup.make_method().params
    return float(p.init_low), float(p.init_high)


def random_teams(setup, n: int) -> np.ndarray:
    """n random teams (n, n_predators, controller_genes), U[init_low, init_high], from the run seed's own
    stream."""
    from cone_mj.core.layout import CONTROLLER_GENES
    from cone_mj.core.seeds import random_teams_rng

    low, high = init_range(setup)
    rng = random_teams_rng(setup.seed)
    return rng.uniform(low, high, size=(n, setup.task.n_predators, CONTROLLER_GENES))


def _policy(kind: str, setup, seeds: np.ndarray, n_epochs: int):
    """The batched policy of a baseline over len(seeds) * n_epochs simulations (seed-major)."""
    from cone_mj.control import HeuristicPredator, PredatorNet

    if kind == "heuristic":
        return HeuristicPredator()
    if kind == "random":
        return PredatorNet(np.repeat(random_teams(setup, len(seeds)), n_epochs, axis=0))
    raise ValueError(f"baseline {kind!r} is not allowed: choose from {', '.join(BASELINES)}")


def rollout(kind: str, setup, seeds, *, trace: bool = False):
    """The baseline on one lifetime per seed (every epoch of each, seed-major), in the run's settings."""
    evaluator = setup.factory()
    seeds = np.asarray(seeds, dtype=np.uint64).ravel()
    n_ep = evaluator.n_epochs
    sims = np.repeat(seeds, n_ep)
    epochs = np.tile(np.arange(n_ep), len(seeds))
    return evaluator.rollout(_policy(kind, setup, seeds, n_ep), sims, epochs, trace=trace), n_ep


def score(kind: str, setup, lifetimes: int | None = None) -> dict:
    """The baseline's held-out test, in summary.json's `test` format (fitness, capture fitness per
    lifetime)."""
    seeds = heldout(setup, lifetimes)
    res, n_ep = rollout(kind, setup, seeds)
    capture = res.capture.reshape(len(seeds), n_ep).mean(axis=1)
    fitness = res.fitness.reshape(len(seeds), n_ep, -1).mean(axis=(1, 2))
    return {
        "lifetimes": len(seeds),
        "fitness": float(fitness.mean()),
        "capture_fitness": float(capture.mean()),
        "capture_fitness_sd": float(capture.std()),
        "lifetimes_with_capture": int(np.count_nonzero(capture > 0)),
        "capture_per_lifetime": [float(v) for v in capture],
    }


# the run-table columns a baseline row shares with its runs (everything that fixes its held-out lifetimes):
# a run's identity columns but its method
SHARED = tuple(c for c in RESULT_COLUMNS if c != "method")


def baseline_rows(runs: pd.DataFrame, context: list[str], setup_of) -> pd.DataFrame:
    """One row per baseline per data set (task, context, seed) of the complete runs, in the runs frame's
    columns: method = heuristic | random, test_* as a run's held-out test. `setup_of(path)` rebuilds a run's
    Setup.
    """
    done = runs[runs["complete"].astype(bool)]
    keys = [k for k in dict.fromkeys([*SHARED, *context]) if k in done.columns]
    # a baseline has no method parameter: one row a seed, None there, so results.everywhere puts it in each
    # data set a parameter makes (grouped by it, CNE's runs and MESP's would score the seed twice)
    params = [k for k in keys if k.startswith(METHOD_PARAMS)]
    keys = [k for k in keys if k not in params]
    rows = []
    for _, group in done.groupby(keys, sort=False, dropna=False):
        first = group.iloc[0]
        setup = setup_of(Path(first["path"]))
        for kind in BASELINES:
            test = score(kind, setup)
            row = {**{k: first[k] for k in keys}, **dict.fromkeys(params)}
            row.update(
                run=f"{kind}_{first['task_tag']}_seed{first['seed']}",
                sweep="",
                method=kind,
                complete=True,
                path="",
                generations_done=np.nan,
                best_fitness=np.nan,
                wall_seconds=np.nan,
                **{f"test_{k}": v for k, v in test.items() if k != "capture_per_lifetime"},
            )
            rows.append(row)
    return pd.DataFrame(rows)


def baseline_tests(
    runs: pd.DataFrame, family: list[str], value: str, within: list[str], alpha: float = 0.05
) -> pd.DataFrame:
    """Each method of `family` against each baseline present, per data set of `within`: stats.pair_test's
    tests at a Bonferroni threshold over these method-baseline comparisons (the methods' own pairwise tests
    keep theirs). The baselines and a method without a splitting parameter are in each of its data sets, as
    in the methods' own tests."""
    from cone_mj.analysis import stats
    from cone_mj.analysis.results import everywhere

    rows = []
    data = stats.fittest(everywhere(runs, [k for k in within if k.startswith(METHOD_PARAMS)]), value)
    for key, block in stats._groups(data, within):
        present = set(block["method"])
        pairs = [(m, b) for m in family if m in present for b in BASELINES if b in present]
        for m, b in pairs:
            xa = block.loc[block["method"] == m, value].to_numpy(float)
            xb = block.loc[block["method"] == b, value].to_numpy(float)
            rows.append(
                {
                    **dict(zip(within, key, strict=True)),
                    "a": m,
                    "b": b,
                    "comparisons": len(pairs),
                    **stats.pair_test(xa, xb, alpha / len(pairs)),
                }
            )
    return pd.DataFrame(rows, columns=[*within, *stats.PAIR_COLUMNS])
