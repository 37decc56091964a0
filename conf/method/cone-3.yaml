# CONE-3 (Sect. 4.6): CONE without GDM and SDM: no recombination between populations.
name: cone-3
population_size: null
# credit: participations, ESP's published rule, is the default since E1 of the credit campaign
# (docs/algorithms.md, "Credit"); credit: focal is the paper's literal text, and a config.yaml that
# names no credit (every run written before) reads as focal.
params: {credit: participations}
