# CONE-1 (Sect. 4.6): CONE without the GDM (use_gdm=false).
name: cone-1
population_size: null
params: {}
