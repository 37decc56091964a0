# The regime campaign (issue 18) as jobs: python tools/campaign.py docs/results/regime/campaign.yaml
# --work DIR resumes what was interrupted, starts what is missing and collects into runs/<experiment>/ (HOW.md).
# Each experiment runs from its commit (a worktree under DIR). Before ad138fb that pin did not hold: `python -m`
# put the checkout first on sys.path, so every job ran the checkout's code of its day, which each run's
# versions.json names (H2: da3e517 for 8 runs, later main commits for 12; H3 seeds 0 and 1 started at 0de6169).
# Those commits keep the lock's numeric pins (mujoco 4.0.1, numpy 2.4.6) and the golden runs; da3e517 re-run
# reproduces generations 0-1 of H2 cne seed 4 (run at c246adc) and H3 cone seed 0 (0de6169) in every metric
# (HOW.md). So H3 and H1 run from ad138fb, the first commit whose pin holds and which can resume H3's runs (their
# config.yaml has keys da3e517 does not know). `verdict` is each hypothesis' question for
# cone_mj.campaign.judge (HOW.md), with its Bonferroni families and its equivalence margin (issue 37):
# family.methods: the comparisons the methods' threshold divides 0.05 by (all pairs of the experiment's methods, as
# the paper tabulates them, or the focus against each rival of `against`); family.baselines: those of the baselines'
# question (each of the experiment's methods against the heuristic and random teams); margin: per judged value, the
# difference under which two methods count as comparable (TOST), 10 for both values: 10 iterations immobilized
# per epoch is about 15 % of the hand-written chaser's lab score (65.8) and 9 % of CNE's (107).
# The queue takes the jobs in this order. H3 comes before H1 (the issue lists H1 first, "most information per
# core-hour first"): measured here, H3's verdict costs about 13 core-hours (3 runs) and H1's about 90 (20 runs).
experiments:
  h2-valtask3-lab:  # H2: the paper's capture rule for validation task 3 (three predators immobilize the prey)
    overrides: [task=validation, task.task_id=3, protocol=lab]
    methods: [cne, ccga, mesp, cone]
    seeds: [0, 1, 2, 3, 4]
    commit: da3e517
    verdict: {question: "does CONE lead when three predators must immobilize the prey?", focus: cone,
              family: {methods: 6, baselines: 8}, margin: {test_capture_fitness: 10, test_fitness: 10}}
  h3-lab150:  # H3: CONE with 150 generations
    overrides: [protocol=lab, protocol.generations=150]
    methods: [cone]
    seeds: [0, 1, 2]
    commit: ad138fb
    verdict: {question: "does CONE at 150 generations beat the four methods at 50 (lab-team2)?", focus: cone,
              against: lab-team2, family: {methods: 4, baselines: 2},
              margin: {test_capture_fitness: 10, test_fitness: 10}}
  h1-search:  # H1: a search-dominated arena
    overrides: [protocol=search]
    methods: [cne, ccga, mesp, cone]
    seeds: [0, 1, 2, 3, 4]
    commit: ad138fb
    verdict: {question: "does CONE lead in a search-dominated arena?", focus: cone,
              family: {methods: 6, baselines: 8}, margin: {test_capture_fitness: 10, test_fitness: 10}}
