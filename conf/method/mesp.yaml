# MESP (docs/algorithms.md). population_size: null = the paper's size (Table 3) x protocol.population_scale.
name: mesp
population_size: null
# credit: participations, ESP's published rule, is the default since E1 of the credit campaign
# (docs/algorithms.md, "Credit"); credit: focal is the paper's literal text, and a config.yaml that
# names no credit (every run written before) reads as focal.
params: {credit: participations}
