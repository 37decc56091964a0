# @package _global_
# Paper Sect. 3.3: the validation tasks 1-3 (1 collision, 2 two predators at once, 3 immobilized by three)
# with CNE, CCGA, MESP and CONE, 20 seeds each.
# Size: 4 methods x 3 tasks x 20 seeds = 240 runs (docs/experiments.md: wall times).
# Run: cone-mj -m +experiment=validation protocol=lab   (command-line values replace these, e.g. seed=0,1,2)
defaults:
  - override /task: validation
hydra:
  sweeper:
    params:
      method: cne,ccga,mesp,cone
      task.task_id: 1,2,3
      seed: range(0,20)
