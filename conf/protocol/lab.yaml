# Real comparisons on one machine: the paper's populations (CONE team type 2: 602 evaluations per
# generation), 2 epochs of 300 iterations, a 1 m arena (captures are rare in larger ones); <= 1 h on 2 cores.
# Random teams practically never immobilize the prey, so the paper's fitness alone is flat at this scale.
# lab adds, beyond the paper (docs/protocols.md, measured there): the approach term (+ 0.1 x the
# k-th closest predator's closeness to the prey per iteration, k = 2), initial genes U[-1, 1] instead of U[0, 1], and
# one set of start positions per generation for every evaluation. metrics.csv and summary.json report
# the capture fitness (the paper's) apart. protocol=paper is the paper's setting throughout.
name: lab
generations: 50
n_epochs: 2
iterations: 300
arena_side: 1.0
population_scale: 1.0
idle_exclusion: false  # no idle penalty
approach_weight: 0.1
method_params:
  init_low: -1.0       # initial genes U[-1, 1] (the paper: U[0, 1])
  shared_starts: true  # every evaluation of a generation sees the same start positions
physics: wheels  # wheels | planar (docs/world.md); +task.options.physics= overrides
