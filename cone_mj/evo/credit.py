"""Credit: which team evaluations make a genotype's fitness when it is scored beside random partners.

`focal` is the paper's text (Sect. 3.3.5.2: a genotype's fitness is that of the one controller it was selected
to be evaluated in); `participations` is ESP's and Multi-Agent ESP's published rule (Gomez & Miikkulainen;
Yong & Miikkulainen, the paper's [109]): the mean over every team evaluation of the generation the genotype
took part in, at no extra cost. docs/algorithms.md, "Credit".
"""

from __future__ import annotations

import numpy as np

CREDIT = ("focal", "participations")


def participation_credit(keys: np.ndarray, predators: np.ndarray, result, size: int) -> dict[str, np.ndarray]:
    """Each genotype's credit over its participations: fitness averaged, behaviour counts summed.

    keys (T, k): flat genotype index of each of team t's k participants; predators (T, k) (or broadcastable):
    the predator each plays, whose fitness it takes. Returns fitness, switches, possible (size,) and
    label_counts (size, labels); a genotype without a participation gets NaN fitness and zero counts.
    """
    keys = np.asarray(keys, dtype=np.int64)
    t = np.broadcast_to(np.arange(keys.shape[0])[:, None], keys.shape)
    pred = np.broadcast_to(np.asarray(predators, dtype=np.int64), keys.shape)
    flat, t, pred = keys.ravel(), t.ravel(), pred.ravel()
    count = np.bincount(flat, minlength=size).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        fitness = (
            np.bincount(flat, weights=np.asarray(result.fitness, dtype=float)[t, pred], minlength=size)
            / count
        )
    labels = np.asarray(result.label_counts)[t, pred]  # (P, labels)
    label_counts = np.zeros((size, labels.shape[-1]), dtype=labels.dtype)
    np.add.at(label_counts, flat, labels)

    def total(x):
        return np.bincount(flat, weights=np.asarray(x)[t, pred], minlength=size).astype(np.int64)

    return {
        "fitness": fitness,
        "switches": total(result.switches),
        "possible": total(result.possible),
        "label_counts": label_counts,
    }


def assign_participations(state, credit: dict[str, np.ndarray]) -> None:
    """A method state's fitness and behaviour summaries from `participation_credit` (label: the most
    counted)."""
    shape = state.fitness.shape
    state.fitness = credit["fitness"].reshape(shape)
    state.switches = credit["switches"].reshape(shape)
    state.possible = credit["possible"].reshape(shape)
    state.label = np.argmax(credit["label_counts"], axis=-1).reshape(shape)
