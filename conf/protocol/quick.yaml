# make run, a newcomer's first run: the best fitness visibly rises within 5 minutes on 2 cores.
# The immobilization fitness alone stays at 0 this early (random and young teams practically never
# immobilize the prey), so quick adds documented terms (docs/protocols.md): the paper's idle-exclusion
# penalty (Sect. 4.7, -1 per predator per stationary iteration), so fitness starts far below 0 and rises
# as the predators learn to keep moving, and lab's settings beyond the paper: the approach term
# (+ 0.1 x the k-th closest predator's closeness to the prey per iteration, k = 2 of the capture rule),
# initial genes U[-1, 1], one set of
# start positions per generation. The capture fitness (the paper's) is reported apart.
name: quick
generations: 35
n_epochs: 2
iterations: 150
arena_side: 1.0
population_scale: 0.25
idle_exclusion: true
approach_weight: 0.1
method_params:
  init_low: -1.0       # initial genes U[-1, 1] (the paper: U[0, 1])
  shared_starts: true  # every evaluation of a generation sees the same start positions
physics: wheels  # wheels | planar (docs/world.md); +task.options.physics= overrides
