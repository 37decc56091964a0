# CI and tests: a few generations of tiny populations, 50-iteration epochs; seconds.
name: smoke
generations: 3
n_epochs: 1
iterations: 50
arena_side: 1.0
population_scale: 0.05  # the smallest populations whose elites are not empty (e.g. CONE: 24 per population)
idle_exclusion: false  # the paper's fitness: iterations with the prey immobilized
approach_weight: 0.0  # the paper's fitness alone (no approach term)
physics: wheels  # wheels | planar (docs/world.md); +task.options.physics= overrides
