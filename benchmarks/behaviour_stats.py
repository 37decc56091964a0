"""Distribution of S and of specialization labels over random and evolved teams, per labeller
(docs/behaviour.md).

Random teams draw every gene U[0, 1] (the paper) and U[-1, 1] (quick, lab);
evolved teams come from run directories (runs/<dir>): their best_team.npz,
the checkpoint's last and run-best teams, and teams composed from the final
populations' fittest genotypes. Every team lives one lifetime (traced, the
same seeds for every group) and each labeller labels the same iterations,
exactly as the evaluator would; one JSON lands in benchmarks/results/.

    .venv/bin/python benchmarks/behaviour_stats.py --runs runs/*_quick_seed1
"""

from __future__ import annotations

import argparse
import itertools
import json
import time
from pathlib import Path

import numpy as np

from cone_mj.control import PredatorNet
from cone_mj.evaluate.evaluator import Evaluator
from cone_mj.tasks import get_task
from cone_mj.tasks.behaviour import LABELLERS

OUT = Path(__file__).parent / "results" / "behaviour_stats.json"
PERCENTILES = (0, 10, 25, 50, 75, 90, 100)
BST = 0.5
REPEAT_OFFSET = 1_000_000  # seeds of the second, independent lifetime of every team


def random_teams(n_teams: int, n_pred: int, low: float, seed: int) -> np.ndarray:
    """Teams (n_teams, n_pred, 144) with every gene U[low, 1]."""
    return np.random.default_rng(seed).uniform(low, 1.0, (n_teams, n_pred, 144))


def _ranked(fitness: np.ndarray, axis: int = -1) -> np.ndarray:
    """Indices that sort `fitness` best first along `axis`."""
    return np.argsort(-fitness, axis=axis, kind="stable")


def population_teams(genomes: np.ndarray, fitness: np.ndarray, n_pred: int, n_teams: int) -> list[np.ndarray]:
    """Teams of the r-th fittest genotypes, r < n_teams, for CNE (P, G), CCGA (n, P, G), MESP/CONE (n, u, m,
    L)."""
    n_teams = min(n_teams, fitness.shape[-1])  # no more teams than genotypes per (sub-)population
    if genomes.ndim == 2:  # CNE: one genotype plays every predator
        return [np.repeat(genomes[i][None], n_pred, axis=0) for i in _ranked(fitness)[:n_teams]]
    order = _ranked(fitness)
    if genomes.ndim == 3:  # CCGA: one population per predator
        return [np.stack([genomes[p, order[p, r]] for p in range(n_pred)]) for r in range(n_teams)]
    # MESP/CONE: predator p is neuron r of each of its sub-populations, concatenated
    return [
        np.stack(
            [
                np.concatenate([genomes[p, s, order[p, s, r]] for s in range(genomes.shape[1])])
                for p in range(n_pred)
            ]
        )
        for r in range(n_teams)
    ]


def evolved_teams(run_dir: Path, per_run: int) -> np.ndarray:
    """The evolved teams of one run directory, (n_teams, n_pred, 144)."""
    best = np.load(run_dir / "best_team.npz")["team"]
    with np.load(run_dir / "checkpoint" / "state.npz") as st:
        teams = [best, st["best_team"], st["run_best_team"]]
        teams += population_teams(st["genomes"], st["fitness"], best.shape[0], per_run)
    return np.stack(teams)


def run_method(run_dir: Path) -> str:
    """The method that evolved a run's best team."""
    with np.load(run_dir / "best_team.npz") as f:
        return str(f["method"])


def _pct(x: np.ndarray) -> dict:
    return {f"p{q}": round(float(np.percentile(x, q)), 4) for q in PERCENTILES}


def label_sequences(ev: Evaluator, teams: np.ndarray, seed: int, labellers: dict) -> tuple[dict, np.ndarray]:
    """Labels (E, T, n_teams, n_pred) of every labeller on one traced rollout of every team's lifetime, and
    capture."""
    n_teams, n_ep = len(teams), ev.n_epochs
    team_idx, epoch_idx = np.tile(np.arange(n_teams), n_ep), np.repeat(np.arange(n_ep), n_teams)
    seeds = np.arange(n_teams, dtype=np.uint64)[team_idx] + np.uint64(seed)
    out = ev.rollout(PredatorNet(teams[team_idx]), seeds, epoch_idx, trace=True)
    cmd, light = out.trace["command"][:, :, : ev.n_predators], out.trace["light"]
    assert len(cmd) == ev.task.iterations, "pursuit epochs run their full length"
    # (T, E * n_teams, n_pred)
    labels = {
        name: np.stack([lab.classify(c, li) for c, li in zip(cmd, light, strict=True)])
        for name, lab in labellers.items()
    }
    shape = (len(cmd), n_ep, n_teams, ev.n_predators)
    return {k: np.moveaxis(v.reshape(shape), 0, 1) for k, v in labels.items()}, out.capture.reshape(
        n_ep, n_teams
    )


def s_and_label(seq: np.ndarray, n_labels: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """S = A / N, label counts and specialization label per (team, predator) of sequences (E, T, n_teams,
    n_pred)."""
    changed = seq[:, 1:] != seq[:, :-1]
    s = changed.sum(axis=(0, 1)) / (seq.shape[0] * (seq.shape[1] - 1))
    counts = np.stack([(seq == k).sum(axis=(0, 1)) for k in range(n_labels)], axis=-1)
    return s, counts, np.argmax(counts, axis=-1)


def repeatability(seq: np.ndarray, again: np.ndarray, n_labels: int) -> dict:
    """How much S and the label are the controller's own: agreement between two independent lifetimes."""
    (s1, _, top1), (s2, _, top2) = s_and_label(seq, n_labels), s_and_label(again, n_labels)
    r = np.corrcoef(s1.ravel(), s2.ravel())[0, 1] if s1.std() > 0 and s2.std() > 0 else float("nan")
    return {
        "label_agreement": round(float((top1 == top2).mean()), 4),
        "S_correlation": round(float(r), 4),
        "abs_S_difference": _pct(np.abs(s1 - s2).ravel()),
    }


def summarise(seq: np.ndarray, labels: tuple[str, ...], capture: np.ndarray) -> dict:
    """S and label statistics of label sequences (E, T, n_teams, n_pred): per predator, per team, per
    iteration."""
    changed = seq[:, 1:] != seq[:, :-1]
    blips = (seq[:, 2:] == seq[:, :-2]) & changed[:, :-1]  # A-B-A: left one label for one iteration
    s, counts, top = s_and_label(seq, len(labels))
    specialized = s < BST
    pairs = list(itertools.combinations(range(s.shape[1]), 2))
    similar = np.mean(
        [specialized[:, i] & specialized[:, j] & (top[:, i] == top[:, j]) for i, j in pairs], axis=0
    )
    share = counts.sum(axis=(0, 1)) / counts.sum()
    return {
        "S": _pct(s.ravel()),
        "S_histogram": np.histogram(s.ravel(), bins=10, range=(0, 1))[0].tolist(),
        "S_mean": round(float(s.mean()), 4),
        "specialized_fraction": round(float(specialized.mean()), 4),
        "label_of_predators": {name: int((top == k).sum()) for k, name in enumerate(labels)},
        "label_share_of_iterations": {name: round(float(share[k]), 4) for k, name in enumerate(labels)},
        "distinct_labels_per_team": _pct(np.array([len(set(row)) for row in top])),
        "abs_S_difference_in_team": _pct(np.concatenate([np.abs(s[:, i] - s[:, j]) for i, j in pairs])),
        "similar_pairs_fraction": round(float(similar.mean()), 4),
        "one_iteration_blips_share_of_switches": round(float(2 * blips.sum() / max(changed.sum(), 1)), 4),
        "capture_fitness_mean": round(float(capture.mean()), 4),
    }


def measure(groups: dict[str, np.ndarray], args) -> dict:
    """Every group rolled out twice (two independent lifetimes, the same seeds for every group), every
    labeller."""
    task = get_task("pursuit", team_type=args.team_type, arena_side=args.arena, iterations=args.iterations)
    ev = Evaluator(task, n_epochs=args.epochs)
    labellers = {name: make() for name, make in LABELLERS.items()}
    out = {}
    for group, teams in groups.items():
        started = time.perf_counter()
        seqs, capture = label_sequences(ev, teams, args.seed, labellers)
        again, _ = label_sequences(ev, teams, args.seed + REPEAT_OFFSET, labellers)
        out[group] = {"n_teams": len(teams), "seconds": round(time.perf_counter() - started, 1)}
        for name, lab in labellers.items():
            out[group][name] = stats = summarise(seqs[name], tuple(lab.labels), capture)
            stats["second_lifetime"] = repeatability(seqs[name], again[name], len(lab.labels))
            print(f"{group} {name}: S {stats['S']}  labels {stats['label_of_predators']}")
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--teams", type=int, default=200, help="random teams per gene range (0: none)")
    ap.add_argument(
        "--runs", nargs="*", default=[], help="run directories with best_team.npz and checkpoint/"
    )
    ap.add_argument("--per-run", type=int, default=4, help="teams composed from each run's final populations")
    ap.add_argument("--team-type", type=int, default=2)
    ap.add_argument("--epochs", type=int, default=2)
    ap.add_argument("--iterations", type=int, default=300)
    ap.add_argument("--arena", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    n_pred = get_task("pursuit", team_type=args.team_type).n_predators
    groups = {
        f"random U[{low:g},1]": random_teams(args.teams, n_pred, low, args.seed)
        for low in (0.0, -1.0)
        if args.teams > 0
    }
    evolved = {Path(r): evolved_teams(Path(r), args.per_run) for r in args.runs}
    for run, teams in evolved.items():
        groups[f"evolved {run_method(run)} ({run.name})"] = teams
    if len(evolved) > 1:
        groups["evolved, all runs"] = np.concatenate(list(evolved.values()))
    stats = {
        "setup": {k: (v if not isinstance(v, Path) else str(v)) for k, v in vars(args).items()},
        "bst": BST,
        "groups": measure(groups, args),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(stats, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
