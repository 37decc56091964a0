# A search-dominated world on one machine (issue 18, docs/protocols.md "The `search` protocol"): lab's
# settings (the paper's populations, planar robots, the approach term 0.3 closest_k, shared start positions,
# 50 generations, 2 epochs) in a 2 m arena with 1,000-iteration epochs and the paper's initial genes U[0, 1].
# Chosen from the regime table (python benchmarks/regime.py, team type 2, 20 held-out lifetimes): random teams
# have the prey in sensor range in 10-11 % of iterations (lab 83 %, paper 0.11 %), while the heuristic team
# captures in 21 of 40 epochs (61 of 120 over 60 lifetimes); 2 m x 600 iterations gave it 14 of 40, and 1.8 m
# lets random teams see the prey 15.3 % of the time. Screened before a campaign (cone-mj method=cone
# protocol=search protocol.generations=3 seed=0 render=false workers=1, 2 shared cores):
# - n_epochs 2, not 4: 4 epochs simulate twice the iterations per generation (2.41 M vs 1.20 M; 434-541 s vs
#   334-364 s a generation with one worker beside other jobs; about 58 s vs 29 s at the probe's 2-core rate,
#   so 16 h vs 8 h for 20 runs of 50 generations) and do not make one generation's shared starts rank teams
#   any more repeatably: 60 random teams ranked on 6 start sets agree with Spearman median 0.05 (4 epochs)
#   vs 0.03 (2); 4 epochs only cut the teams scoring 0 from 33 % to 5 %.
# - init_low 0.0 (U[0, 1], the paper's), not lab's -1.0: CONE's sub-populations start 0.30-0.32 apart
#   (gdm_min) instead of 0.57-0.63, so a GST drawn above that recombines between populations from
#   generation 0 (seed 3, GST 0.451: 8 recombinations in generation 0 under U[0, 1], none under U[-1, 1]);
#   seed 0's GST 0.064 stays below both. Random teams see the prey about as often (10.2 % vs 11.3 %).
name: search
generations: 50
n_epochs: 2
iterations: 1000
arena_side: 2.0
population_scale: 1.0
idle_exclusion: false  # no idle penalty
approach_weight: 0.3
approach_rule: closest_k
method_params:
  init_low: 0.0        # initial genes U[0, 1], the paper's (lab: U[-1, 1]); see the header
  shared_starts: true  # every evaluation of a generation sees the same start positions
physics: planar  # wheels | planar (docs/world.md); the planar model keeps the 20-run campaign within 8 hours
