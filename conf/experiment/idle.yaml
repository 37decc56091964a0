# @package _global_
# Paper Sect. 4.7: idle behaviour exclusion. CCGA, MESP and CONE re-run with the idle penalty (-1 per predator
# per stationary iteration) and without it, on pursuit team types 1-10, 20 seeds each; the report compares them.
# Size: 3 methods x 2 (idle_exclusion true, false) x 10 team types x 20 seeds = 1200 runs (docs/experiments.md).
# Run: cone-mj -m +experiment=idle protocol=lab protocol.arena_side=0.85   (command-line values replace these, e.g. seed=0,1,2)
hydra:
  sweeper:
    params:
      method: ccga,mesp,cone
      idle_exclusion: true,false
      task.team_type: range(1,11)
      seed: range(0,20)
