# Real comparisons on one machine: the paper's populations (CONE team type 2: 602 evaluations per
# generation), 2 epochs of 300 iterations, a 0.8 m arena (team type 10's 8 robots need
# protocol.arena_side=0.85); about 10-25 min per run on 2 cores with the planar robot model.
# Random teams practically never immobilize the prey, so the paper's fitness alone is flat at this scale.
# lab adds, beyond the paper (docs/protocols.md, measured there): the approach term (+ 0.3 x the mean
# closeness of the k = 2 closest predators to the prey per iteration, approach_rule closest_k), initial
# genes U[-1, 1] instead of U[0, 1], and one set of start positions per generation for every evaluation.
# metrics.csv and summary.json report the capture fitness (the paper's) apart. protocol=paper is the
# paper's setting throughout (wheels).
name: lab
generations: 50
n_epochs: 2
iterations: 300
arena_side: 0.8
population_scale: 1.0
idle_exclusion: false  # no idle penalty
approach_weight: 0.3
approach_rule: closest_k
method_params:
  init_low: -1.0       # initial genes U[-1, 1] (the paper: U[0, 1])
  shared_starts: true  # every evaluation of a generation sees the same start positions
physics: planar  # wheels | planar (docs/world.md); the planar model keeps lab runs repeatable over seeds
