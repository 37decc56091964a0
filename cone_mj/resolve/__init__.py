"""A run's config resolved into what its evaluations need, below the runner (experiment/) and the read side
(analysis/), which both build a run's evaluator and method from it with this same code.

- `config_schema`: the keys a config may hold and their defaults (the dataclasses Hydra composes against), an
  earlier version's config migrated to today's keys, plain data typed against the schema;
- `config_error`: `ConfigError`, one line under the config key that set a bad value, and `check` (an owner's
  check under that key);
- `task`: the task, the prey and the world options -> the `EvaluatorFactory` (and the physics and task tag);
- `method_params`: the method's parameters -> its Params, built once (the population size, the memory it
  needs);
- `setup`: `Setup` (what a run's evaluations are), from a config of any version (`setup`) or a typed one.
"""
