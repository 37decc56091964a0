# @package _global_
# Paper Fig. 15 / Sect. 4.6: CONE and its ablations CONE-1 (no GDM), CONE-2 (no SDM), CONE-3 (neither),
# CONE-4 (no elite evaluation) on pursuit team types 1-10, 20 seeds each.
# Size: 5 methods x 10 team types x 20 seeds = 1000 runs (docs/experiments.md: wall times).
# Run: cone-mj -m +experiment=fig15 protocol=lab protocol.arena_side=0.85   (command-line values replace these, e.g. seed=0,1,2)
hydra:
  sweeper:
    params:
      method: cone,cone-1,cone-2,cone-3,cone-4
      task.team_type: range(1,11)
      seed: range(0,20)
