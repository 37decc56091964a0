"""Behavioural specialization S = A / N (Nitschke, Schut & Eiben 2012, Sect. 2.2; SPEC §6).

A = label changes over a lifetime, N = possible changes (iterations - 1 summed
over epochs). S < BST means specialized; the specialization label is the most
frequent label. Computed from an evaluator's summaries (switches, possible,
label_counts) so every method can log it and CONE's SDM can use it.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from itertools import pairwise

import numpy as np

from cone_mj.core import checks

BST = 0.5  # Table 3: behavioural specialization threshold


def check_bst(bst: float) -> float:
    """`bst` as a float, or ValueError when it lies outside [0, 1]."""
    return checks.real("bst", bst, 0.0, 1.0, what="the behavioural specialization threshold")


def _is_epoch_list(seq) -> bool:
    return len(seq) > 0 and all(isinstance(x, (list, tuple, np.ndarray)) for x in seq)


def switch_summary(labels_seq, labels: Sequence | None = None):
    """Count the label changes A and the possible changes N of a label sequence, or of per-epoch sequences.

    A counts changes between consecutive labels inside each epoch, N = sum of (len - 1) over epochs.

    Args:
        labels_seq (Sequence): one lifetime's labels, or a list of per-epoch label sequences.
        labels: the label names; None: `counts` is a Counter.

    Returns:
        (tuple[int, int, Counter | np.ndarray]): (A, N, counts): counts is a Counter of label ->
            iterations, or an int array in the order of `labels` when given.

    Raises:
        ValueError: a label that is not among `labels`.
    """
    epochs = list(labels_seq) if _is_epoch_list(list(labels_seq)) else [labels_seq]
    switches = possible = 0
    counts: Counter = Counter()
    for epoch in epochs:
        epoch = list(np.asarray(epoch).tolist())
        switches += sum(1 for x, y in pairwise(epoch) if x != y)
        possible += max(len(epoch) - 1, 0)
        counts.update(epoch)
    if labels is not None:
        unknown = set(counts) - set(labels)
        if unknown:
            raise ValueError(f"labels {sorted(map(str, unknown))} are not among {tuple(labels)}")
        counts = np.array([counts[name] for name in labels], dtype=np.int64)
    return switches, possible, counts


def specialization(switches, possible):
    """Compute the specialization S = A / N elementwise; S = 1 (no evidence of specialization) where N = 0.

    Args:
        switches (ArrayLike): A, the label changes.
        possible (ArrayLike): N, the possible changes.

    Returns:
        (float | np.ndarray): S, a float for scalars; S < BST means specialized.
    """
    a = np.asarray(switches, dtype=float)
    n = np.asarray(possible, dtype=float)
    s = np.divide(a, n, out=np.ones(np.broadcast(a, n).shape), where=n > 0)
    return float(s) if s.ndim == 0 else s


def label_index(label_counts) -> np.ndarray | int:
    """Index of the most frequent label along the last axis (ties: the first label)."""
    idx = np.argmax(np.asarray(label_counts), axis=-1)
    return int(idx) if np.ndim(idx) == 0 else idx


def specialization_label(label_counts, labels: Sequence[str]) -> str:
    """Name of the most frequent label of one predator's lifetime."""
    return str(labels[label_index(label_counts)])


def is_specialized(s, bst: float = BST):
    """S < BST (elementwise)."""
    out = np.asarray(s) < check_bst(bst)
    return bool(out) if out.ndim == 0 else out


def summarize(result, bst: float = BST) -> dict:
    """Per (team, predator) S, label index and specialized flag of an EvalResult."""
    s = specialization(result.switches, result.possible)
    return {"S": s, "label": label_index(result.label_counts), "specialized": is_specialized(s, bst)}
