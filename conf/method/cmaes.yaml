# CMA-ES (docs/algorithms.md, "CMA-ES"; pip install -e '.[es]'). population_size: null = the equal budget
# (CONE's evaluations per generation) x protocol.population_scale, in whole teams.
name: cmaes
population_size: null
params: {}
