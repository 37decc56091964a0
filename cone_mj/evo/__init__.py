"""Neuro-evolution methods of Nitschke, Schut & Eiben, "Evolving team behaviors with
specialization", Genetic Programming and Evolvable Machines (2012): CNE, CCGA,
MESP and CONE (with the CONE-1..4 ablations). Pure numpy: this package never
imports MuJoCo; it talks to the world only through an evaluator.
"""

from __future__ import annotations

from cone_mj.evo.base import EvalRequest, EvoParams, Method, State, evaluation_seeds
from cone_mj.evo.ccga import CCGA, CCGAParams
from cone_mj.evo.cne import CNE, CNEParams
from cone_mj.evo.cone import CONE, VARIANTS, CONEParams, CONEState
from cone_mj.evo.genome import default_population_size
from cone_mj.evo.mesp import MESP, MESPParams
from cone_mj.evo.specialization import specialization, switch_summary
from cone_mj.evo.trainer import TrainResult, run, train

ALGORITHMS: dict[str, type[Method]] = {"cne": CNE, "ccga": CCGA, "mesp": MESP, "cone": CONE}
METHOD_NAMES = (*ALGORITHMS, *VARIANTS)


def make_method(name: str, seed: int = 0, **params) -> Method:
    """A method by name: cne, ccga, mesp, cone, or an ablation cone-1..cone-4 (SPEC §5)."""
    key = str(name).lower()
    if key in VARIANTS:
        overrides = {**VARIANTS[key], **params}
        clash = {k for k in VARIANTS[key] if k in params and params[k] != VARIANTS[key][k]}
        if clash:
            raise ValueError(f"{name} fixes {', '.join(sorted(clash))}; do not override it")
        return CONE(seed=seed, **overrides)
    if key not in ALGORITHMS:
        raise ValueError(f"unknown method {name!r}; allowed: {', '.join(METHOD_NAMES)}")
    return ALGORITHMS[key](seed=seed, **params)


__all__ = [
    "ALGORITHMS", "CCGA", "CCGAParams", "CNE", "CNEParams", "CONE", "CONEParams", "CONEState", "EvalRequest",
    "EvoParams", "MESP", "MESPParams", "METHOD_NAMES", "Method", "State", "TrainResult", "VARIANTS",
    "default_population_size", "evaluation_seeds", "make_method", "run", "specialization", "switch_summary", "train",
]  # fmt: skip
