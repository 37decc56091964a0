# The credit campaign (issue 37) as jobs: python tools/campaign.py docs/results/credit/campaign.yaml
# --work DIR resumes what was interrupted, starts what is missing and collects into runs/<experiment>/ (HOW.md).
# Is the committed ranking (CNE > CCGA > CONE ~ MESP) a credit artefact? Every experiment is lab, team type 2,
# evolved prey, 5 seeds, compared against the committed lab reference (focal credit, seeds 0-4:
# docs/results/regime/runs/lab-team2). Each experiment runs from its commit (a worktree under DIR), the first
# with credit= and gdm= (2b362b2; focal/pairwise there are bit-identical to the reference's code).
# The order is the issue's: E1 first (it decides the default), then E2, E3, E4.
# Verdict families (issue 37; docs/results/regime/campaign.yaml explains the keys): family.methods is the focus
# against each rival (its experiment's other method and lab-team2's four methods); family.baselines is each of the
# experiment's methods against the heuristic and random teams; margin 10 (iterations immobilized per epoch, about
# 15 % of the chaser's lab score) as in the regime campaign.
experiments:
  e1-participations:  # E1: MESP and CONE credited with the mean over every team they took part in
    overrides: [protocol=lab, +method.params.credit=participations]
    methods: [mesp, cone]
    seeds: [0, 1, 2, 3, 4]
    commit: 2b362b2
    verdict: {question: "does the credit rule change MESP's and CONE's place (lab-team2, focal)?", focus: cone,
              against: lab-team2, family: {methods: 5, baselines: 4}, margin: {test_capture_fitness: 10, test_fitness: 10}}
  e2-ccga-participations:  # E2: CCGA with the same rule
    overrides: [protocol=lab, +method.params.credit=participations]
    methods: [ccga]
    seeds: [0, 1, 2, 3, 4]
    commit: 2b362b2
    verdict: {question: "does the credit rule change CCGA's place (lab-team2, focal)?", focus: ccga,
              against: lab-team2, family: {methods: 4, baselines: 2}, margin: {test_capture_fitness: 10, test_fitness: 10}}
  e3-cone-mechanisms:  # E3: what CONE's mechanisms contribute: no recombination between populations, no elite evaluation
    overrides: [protocol=lab]
    methods: [cone-3, cone-4]
    seeds: [0, 1, 2, 3, 4]
    commit: 2b362b2
    verdict: {question: "does CONE without recombination between populations, or without elite evaluation, differ
                         from CONE (lab-team2)?", focus: cone-3, against: lab-team2,
              family: {methods: 5, baselines: 4}, margin: {test_capture_fitness: 10, test_fitness: 10}}
  e4-regulation:  # E4: CONE with participations, the centroid distance and the regulation on a 50-generation scale
    overrides: [protocol=lab, +method.params.credit=participations, +method.params.gdm=centroid,
                +method.params.gst_window=5, +method.params.sst_window=10]
    methods: [cone]
    seeds: [0, 1, 2, 3, 4]
    commit: 2b362b2
    # against both references: E4 changes the credit rule too, so E1's CONE (participations, pairwise,
    # V = 10, W = 20; the same seeds and starts) is the rival that isolates the regulation (added before
    # seeds 3-4 were in)
    verdict: {question: "does CONE with its regulation on the run's time scale beat CONE (lab-team2, focal; E1,
                         participations)?", focus: cone, against: [lab-team2, e1-participations],
              family: {methods: 6, baselines: 2}, margin: {test_capture_fitness: 10, test_fitness: 10}}
