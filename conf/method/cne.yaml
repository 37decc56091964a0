# CNE (docs/algorithms.md). population_size: null = the paper's size (Table 3) x protocol.population_scale.
name: cne
population_size: null
params: {}
