# The leaderboard's own runs (issue 39): the methods from outside the paper on the benchmark's three tasks, on the
# built-ins' footing (the equal budget, the same training starts and held-out lifetimes).
#   python tools/campaign.py docs/results/leaderboard/campaign.yaml --work DIR --lanes 1 --commit
# resumes what was interrupted, starts what is missing and collects into runs/<experiment>/ (as the credit and
# regime campaigns: docs/results/regime/HOW.md). Then the board:
#   python -m cone_mj.analysis.leaderboard docs/results/regime/runs docs/results/credit/runs \
#       docs/results/leaderboard/runs --out docs/results/leaderboard
# Seeds: 5 on lab team type 2 and lab validation task 3, 3 on the search arena (the issue's). Every job runs from
# commit 942eecc, the first with method=cmaes and the public ask/tell protocol.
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
