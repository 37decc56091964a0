# Real comparisons on one machine: the paper's populations (CONE team type 2: 602 evaluations per
# generation), 2 epochs of 300 iterations, a 1 m arena (captures are rare in larger ones); <= 1 h on 2 cores.
name: lab
generations: 50
n_epochs: 2
iterations: 300
arena_side: 1.0
population_scale: 1.0
idle_exclusion: false  # the paper's fitness: iterations with the prey immobilized
