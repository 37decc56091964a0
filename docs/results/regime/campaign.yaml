# The regime campaign (issue 18) as jobs: python -m cone_mj.experiment.campaign_queue docs/results/regime/campaign.yaml
# --work DIR resumes what was interrupted, starts what is missing and collects into runs/<experiment>/ (HOW.md).
# Each experiment runs from its commit (a worktree under DIR): da3e517 is the lock's commit; protocol=search
# exists from b92b19c on (same lock). `verdict` is each hypothesis' question for cone_mj.experiment.verdicts (HOW.md).
# The queue takes the jobs in this order. H3 comes before H1 (the issue lists H1 first, "most information per
# core-hour first"): measured here, H3's verdict costs about 13 core-hours (3 runs) and H1's about 90 (20 runs).
experiments:
  h2-valtask3-lab:  # H2: the paper's capture rule for validation task 3 (three predators immobilize the prey)
    overrides: [task=validation, task.task_id=3, protocol=lab]
    methods: [cne, ccga, mesp, cone]
    seeds: [0, 1, 2, 3, 4]
    commit: da3e517
    verdict: {question: "does CONE lead when three predators must immobilize the prey?", focus: cone}
  h3-lab150:  # H3: CONE with 150 generations
    overrides: [protocol=lab, protocol.generations=150]
    methods: [cone]
    seeds: [0, 1, 2]
    commit: da3e517
    verdict: {question: "does CONE at 150 generations beat the four methods at 50 (lab-team2)?", focus: cone,
              against: lab-team2}
  h1-search:  # H1: a search-dominated arena
    overrides: [protocol=search]
    methods: [cne, ccga, mesp, cone]
    seeds: [0, 1, 2, 3, 4]
    commit: b92b19c
    verdict: {question: "does CONE lead in a search-dominated arena?", focus: cone}
