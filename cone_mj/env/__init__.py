"""The environment faces of the world: dm_control (`suite`), built on the same world, sensor and capture code
as the fast evaluator."""

from cone_mj.env.suite import Physics, PursuitTask, as_observation, load

__all__ = ["Physics", "PursuitTask", "as_observation", "load"]
