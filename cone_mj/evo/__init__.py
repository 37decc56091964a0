"""Neuro-evolution methods of Nitschke, Schut & Eiben, "Evolving team behaviors with
specialization", Genetic Programming and Evolvable Machines (2012): CNE, CCGA,
MESP and CONE (with the CONE-1..4 ablations). Pure numpy: this package imports
nothing of cone_mj but cone_mj.core (checks, genome layout) and never MuJoCo;
it talks to the world only through an evaluator.
"""

from __future__ import annotations

from cone_mj.core.seeds import evaluation_seeds
from cone_mj.evo.ccga import CCGA, CCGAParams
from cone_mj.evo.cne import CNE, CNEParams
from cone_mj.evo.cone import CONE, VARIANTS, CONEParams, CONEState
from cone_mj.evo.mesp import MESP, MESPParams
from cone_mj.evo.method import Method
from cone_mj.evo.params import EvoParams
from cone_mj.evo.registry import default_population_size, make_method, method_names, methods
from cone_mj.evo.specialization import specialization, switch_summary
from cone_mj.evo.state import EvalRequest, State
from cone_mj.evo.strategy import AskTell, Strategy, StrategyParams
from cone_mj.evo.trainer import TrainResult, run, train


def __getattr__(name: str):
    """METHOD_NAMES (every registry name) and ALGORITHMS (name -> class, no variants), read when asked for.

    They are read from the registry when first asked for, so importing the package loads no other
    package's entry points."""
    if name == "METHOD_NAMES":
        return method_names()
    if name == "ALGORITHMS":
        return {e.name: e.cls for e in methods().values() if not e.fixed}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "ALGORITHMS",
    "AskTell",
    "CCGA",
    "CCGAParams",
    "CNE",
    "CNEParams",
    "CONE",
    "CONEParams",
    "CONEState",
    "EvalRequest",
    "EvoParams",
    "MESP",
    "MESPParams",
    "METHOD_NAMES",
    "Method",
    "State",
    "Strategy",
    "StrategyParams",
    "TrainResult",
    "VARIANTS",
    "default_population_size",
    "evaluation_seeds",
    "make_method",
    "method_names",
    "methods",
    "run",
    "specialization",
    "switch_summary",
    "train",
]
