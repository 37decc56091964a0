# CONE-1 (Sect. 4.6): CONE without the GDM (use_gdm=false).
name: cone-1
population_size: null
# credit: participations, ESP's published rule, is the default since E1 of the credit campaign
# (docs/algorithms.md, "Credit"); credit: focal is the paper's literal text, and a config.yaml that
# names no credit (every run written before) reads as focal.
params: {credit: participations}
