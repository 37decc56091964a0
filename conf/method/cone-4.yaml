# CONE-4 (Sect. 4.6): CONE without elite controller evaluation (elite_evaluation=false).
name: cone-4
population_size: null
# credit: participations, ESP's published rule, is the default since E1 of the credit campaign
# (docs/algorithms.md, "Credit"); credit: focal is the paper's literal text, and a config.yaml that
# names no credit (every run written before) reads as focal.
params: {credit: participations}
