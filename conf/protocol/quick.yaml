# make run, a newcomer's first run: the best fitness visibly rises within 5 minutes on 2 cores.
# The immobilization fitness alone stays at 0 this early (random and young teams practically never
# immobilize the Braitenberg prey), so quick adds the paper's idle-exclusion penalty (Sect. 4.7,
# -1 per predator per stationary iteration): fitness starts far below 0 and rises as the predators
# learn to keep moving. `idle_exclusion=false` gives the paper's fitness alone.
name: quick
generations: 35
n_epochs: 2
iterations: 150
arena_side: 1.0
population_scale: 0.25
idle_exclusion: true
