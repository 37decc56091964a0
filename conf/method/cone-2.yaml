# CONE-2 (Sect. 4.6): CONE without the SDM (use_sdm=false).
name: cone-2
population_size: null
params: {}
