# The paper's numbers (Sect. 3.6): 500 generations, 10 epochs of 1,000 iterations, 10 m arena; cluster only.
name: paper
generations: 500
n_epochs: 10
iterations: 1000
arena_side: 10.0
population_scale: 1.0
idle_exclusion: false  # the paper's fitness: iterations with the prey immobilized
approach_weight: 0.0  # the paper's fitness alone (no approach term)
physics: wheels  # wheels | planar (docs/world.md); +task.options.physics= overrides
