# @package _global_
# Paper Fig. 14 / Sect. 4.5: CNE, CCGA, MESP and CONE on pursuit team types 1-10, 20 seeds each.
# Size: 4 methods x 10 team types x 20 seeds = 800 runs (docs/experiments.md: wall times).
# Run: cone-mj -m +experiment=fig14 protocol=lab protocol.arena_side=0.85   (command-line values replace these, e.g. seed=0,1,2)
hydra:
  sweeper:
    params:
      method: cne,ccga,mesp,cone
      task.team_type: range(1,11)
      seed: range(0,20)
