# cone-mj: evolve a predator team with one method on one task (SPEC §7-8). `cone-mj --help` lists the overrides.
defaults:
  - config_schema   # the structured schema (cone_mj.resolve.config_schema.Config): unknown keys and bad types fail
  - method: cone
  - task: pursuit
  - protocol: quick
  - prey: evolved
  - eval: local
  - logger: csv     # csv | tensorboard | mlflow | wandb, several as logger=[tensorboard,mlflow]
  - _self_
  # cone-mj prints its own lines; Hydra's logging setup would replace every logging handler of the process
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none

seed: 0               # run seed: populations, evaluation start positions, everything
workers: null         # evaluation processes (eval=ray: actors); null = one per core, 0 = in the main process
idle_exclusion: null  # paper Sect. 4.7: -1 per predator per stationary iteration; null = the protocol's choice
render: true          # at the end: curves.png, capture.mp4, capture.png in the run directory; false skips them
resume: null          # runs/<dir>: continue that run from its last complete generation

hydra:
  callbacks:
    validate_jobs:  # plans every job before Hydra writes anything (cone_mj/experiment/callbacks.py)
      _target_: cone_mj.experiment.callbacks.ValidateJobs
  job:
    name: cone_mj
    chdir: false
  run:
    dir: runs/${now:%Y%m%d-%H%M%S}_${method.name}_${cone_mj_task_tag:${task}}_${protocol.name}_seed${seed}
  sweep:
    dir: runs/multirun/${now:%Y%m%d-%H%M%S}
    subdir: ${hydra.job.num}_${method.name}_${cone_mj_task_tag:${task}}_seed${seed}
  help:  # ${cone_mj_options:GROUP}: the registry's names (cone_mj/experiment/groups.py), methods of entry points too
    app_name: cone-mj
    template: |-
      cone-mj: evolve a team of simulated Khepera predators with a neuro-evolution method (Nitschke, Schut & Eiben 2012).

      Usage: cone-mj [override ...]          one run, written to runs/<time>_<method>_<task>_<protocol>_seed<seed>/
             cone-mj -m [override ...]       a sweep (comma lists), written to runs/multirun/<time>/<job>/
             cone-mj resume=runs/<dir>       continue a run from its last complete generation
             cone-mj resume=runs/multirun/<time>  continue a sweep (complete jobs are skipped)
             (python -m cone_mj is the same program; python -m cone_mj.play plays one heuristic epoch)

      Overrides (name=value):
        method=NAME            ${cone_mj_options:method}  (default cone)
        task=NAME              ${cone_mj_options:task}  (default pursuit)
        ${cone_mj_selectors:}
        protocol=NAME          ${cone_mj_options:protocol}  (scale of the run, SPEC §7, §11) (default quick)
        prey=NAME              ${cone_mj_options:prey}  (the shipped evolved prey, as the paper) (default evolved)
        eval=NAME              ${cone_mj_options:eval}  (process pool, Ray actors, or MuJoCo Warp) (default local)
        logger=NAME            ${cone_mj_options:logger}; several: logger=[tensorboard,mlflow]  (default csv)
        seed=N                 run seed >= 0                                                (default 0)
        workers=N              evaluation processes / actors; null = one per core, 0 = in-process (default null)
        idle_exclusion=BOOL    true: -1 per predator per stationary iteration (Sect. 4.7); false: off;
                               null: the protocol's choice (false in every shipped protocol)     (default null)
        render=BOOL            at the end, draw curves.png and film the best team on a held-out lifetime
                               (capture.mp4, capture.png) in the run directory; false skips them (default true)
        resume=DIR             continue runs/<dir>; only workers=, eval=, render=, logger= (and allow_version_change=true,
                               to continue under other mujoco/numpy versions) may be given with it

      Finer settings (key=value):
        protocol.generations=N  protocol.n_epochs=N  protocol.iterations=N  protocol.arena_side=M
        protocol.population_scale=X (0, 1]   method.population_size=N (null = paper size x scale)
        protocol.approach_weight=W [0, 1]  (beyond the paper: + W x closeness to the prey per iteration;
                               quick and lab 0.3, smoke and paper 0; docs/protocols.md)
        protocol.approach_rule=kth|closest_k  (the k-th closest predator, or the mean of the k closest;
                               quick and lab closest_k)    protocol.physics=wheels|planar
        +method.params.NAME=VALUE  (e.g. +method.params.bst=0.4; docs/algorithms.md)
        +task.options.NAME=VALUE   (e.g. +task.options.predator_speed=0.4)   prey.file=FILE.npz
        eval.address=ADDR (eval=ray: a cluster, e.g. auto)   eval.chunks_per_worker=N
        eval.device=cpu|cuda|cuda:N  eval.nworld=N  (eval=warp: the Warp device, worlds per batch)
        logger.tracking_uri=URI (mlflow; null: runs/mlflow/)  logger.experiment=NAME  logger.wandb_mode=offline|online

      Examples:
        cone-mj method=cone task=pursuit task.team_type=2 protocol=quick seed=3
        cone-mj -m method=cone,mesp,ccga task.team_type=1,2 seed=0,1,2 protocol=smoke
        cone-mj protocol=lab eval=ray eval.address=auto
        cone-mj protocol=paper eval=warp eval.device=cuda

      == Configuration groups ==
      $APP_CONFIG_GROUPS

      == Config ==
      $CONFIG

      Hydra's own flags: --cfg job|hydra|all, --info, -m/--multirun, --hydra-help (hydra/launcher=joblib etc.: docs/scaling.md).
