"""The environment faces of the world: dm_control (`suite`), Gymnasium (`gym`) and PettingZoo (`pettingzoo`),
built on the same world, sensor and capture code as the fast evaluator (gym and pettingzoo are imported on
demand)."""

from cone_mj.env.actions import check_action
from cone_mj.env.physics import Physics
from cone_mj.env.pursuit_task import PursuitTask
from cone_mj.env.suite import PursuitEnvironment, as_observation, load

__all__ = ["Physics", "PursuitEnvironment", "PursuitTask", "as_observation", "check_action", "load"]
