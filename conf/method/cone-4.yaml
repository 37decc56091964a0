# CONE-4 (Sect. 4.6): CONE without elite controller evaluation (elite_evaluation=false).
name: cone-4
population_size: null
params: {}
