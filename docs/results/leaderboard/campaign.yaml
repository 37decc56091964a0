# The leaderboard's own runs (issue 39): the methods from outside the paper on the benchmark's three tasks, on the
# built-ins' footing (the equal budget, the same training starts and held-out lifetimes).
#   python tools/campaign.py docs/results/leaderboard/campaign.yaml --work DIR --lanes 1 --commit
# resumes what was interrupted, starts what is missing and collects into runs/<experiment>/ (as the credit and
# regime campaigns: docs/results/regime/HOW.md). Then the board:
#   python -m cone_mj.analysis.leaderboard docs/results/regime/runs docs/results/credit/runs \
#       docs/results/leaderboard/runs --out docs/results/leaderboard
# Seeds: 5 on lab team type 2 and lab validation task 3, 3 on the search arena (the issue's). The CMA-ES jobs run
# from commit 942eecc (the first with method=cmaes), the IPPO jobs from a7ddaed (the first whose campaign queue
# runs IPPO's command: runner: ippo); a queue started from code before a7ddaed refuses the `runner` key, so start
# this file's queue from a7ddaed or later. IPPO's budget is its default (docs/rl.md): a built-in lab run's
# environment iterations / 3, about the same core-hours.
experiments:
  cmaes-lab-team2:  # separable CMA-ES over the whole team, lab, team type 2
    overrides: [protocol=lab]
    methods: [cmaes]
    seeds: [0, 1, 2, 3, 4]
    commit: 942eecc
  cmaes-lab-val3:  # lab, validation task 3 (three predators immobilize the prey)
    overrides: [task=validation, task.task_id=3, protocol=lab]
    methods: [cmaes]
    seeds: [0, 1, 2, 3, 4]
    commit: 942eecc
  cmaes-search:  # the search-dominated arena, team type 2
    overrides: [protocol=search]
    methods: [cmaes]
    seeds: [0, 1, 2]
    commit: 942eecc
  ippo-lab-team2:  # one PPO policy shared by the predators (stable-baselines3), lab, team type 2
    overrides: [protocol=lab, task.team_type=2]
    methods: [ippo]
    seeds: [0, 1, 2, 3, 4]
    runner: ippo
    commit: a7ddaed
  ippo-lab-val3:
    overrides: [task=validation, task.task_id=3, protocol=lab]
    methods: [ippo]
    seeds: [0, 1, 2, 3, 4]
    runner: ippo
    commit: a7ddaed
  ippo-search:
    overrides: [protocol=search, task.team_type=2]
    methods: [ippo]
    seeds: [0, 1, 2]
    runner: ippo
    commit: a7ddaed
