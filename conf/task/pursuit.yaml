# Pursuit-evasion, team types 1-10 (paper Table 1): 2-6 predators, 1-2 prey, prey immobilized by 2 predators.
name: pursuit
team_type: 2
task_id: null
options: {}  # further world/task options, e.g. +task.options.predator_speed=0.4 (cone_mj.tasks.registry.OVERRIDES)
