# make run, a newcomer's first run: 25 generations so that CONE then CNE and the report end within 5 min on 2
# quiet cores (35 took 6 min 4 s; docs/protocols.md, README).
# Random and young teams practically never immobilize the prey, so quick adds documented terms and
# settings beyond the paper (docs/protocols.md): the approach term (+ 0.3 x the mean closeness of the
# k = 2 closest predators to the prey per iteration, approach_rule closest_k), initial genes U[-1, 1],
# one set of start positions per generation, a 0.85 m arena (the smallest that fits every team type:
# 8 robots need 0.83 m), and the planar robot model (3-4x cheaper per iteration than wheels: docs/world.md). No idle penalty: with it the fitness rose by the
# predators learning to keep moving, not to capture. The capture fitness (the paper's) is reported apart.
name: quick
generations: 25
n_epochs: 2
iterations: 150
arena_side: 0.85
population_scale: 0.25
idle_exclusion: false
approach_weight: 0.3
approach_rule: closest_k
method_params:
  init_low: -1.0       # initial genes U[-1, 1] (the paper: U[0, 1])
  shared_starts: true  # every evaluation of a generation sees the same start positions
physics: planar  # wheels | planar (docs/world.md); +task.options.physics= overrides
