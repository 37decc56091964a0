"""The campaign tools, above the runner (experiment/) and the read side (analysis/), which never import them.

- `spec`: a campaign.yaml read and checked, its jobs (`CampaignJob`) and their states; `queue`: the campaign
  continued from its spec (resume, run, collect; `python -m cone_mj.campaign.queue`); `in_flight`: its dry
  run's running jobs and time left; `parking`: interrupted runs kept on storage outside the repository;
- `collect`: finished runs' small files copied into the repository (`cone-mj-collect`); `tidy`: run folders
  rebuilt from a report's tidy CSVs (`cone-mj-collect --from-tidy`);
- `judge`: each hypothesis of a campaign judged from its report; `transfer`: a run's best team in both
  physics; `first_run`: `make run`, the benchmark's question in miniature.

Nothing here runs git: tools/campaign.py makes the worktrees of pinned commits and commits collected runs
(docs/experiments.md, "Campaigns that outlive a session").
"""
