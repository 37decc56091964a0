# MESP (docs/algorithms.md). population_size: null = the paper's size (Table 3) x protocol.population_scale.
name: mesp
population_size: null
params: {}
