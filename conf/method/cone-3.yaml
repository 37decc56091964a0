# CONE-3 (Sect. 4.6): CONE without GDM and SDM: no recombination between populations.
name: cone-3
population_size: null
params: {}
