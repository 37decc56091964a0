hydra:
  run:
    dir: /work/campaign/h3-lab150/cone_team2_seed1
  sweep:
    dir: runs/multirun/${now:%Y%m%d-%H%M%S}
    subdir: ${hydra.job.num}_${method.name}_${cone_mj_task_tag:${task}}_seed${seed}
  launcher:
    _target_: hydra._internal.core_plugins.basic_launcher.BasicLauncher
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params: null
  help:
    app_name: cone-mj
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: "cone-mj: evolve a team of simulated Khepera predators with a neuro-evolution\
      \ method (Nitschke, Schut & Eiben 2012).\n\nUsage: cone-mj [override ...]  \
      \        one run, written to runs/<time>_<method>_<task>_<protocol>_seed<seed>/\n\
      \       cone-mj -m [override ...]       a sweep (comma lists), written to runs/multirun/<time>/<job>/\n\
      \       cone-mj resume=runs/<dir>       continue a run from its last complete\
      \ generation\n       (python -m cone_mj is the same program; python -m cone_mj.play\
      \ plays one heuristic epoch)\n\nOverrides (name=value):\n  method=NAME     \
      \       ${cone_mj_options:method}  (default cone)\n  task=NAME             \
      \ ${cone_mj_options:task}  (default pursuit)\n  ${cone_mj_selectors:}\n  protocol=NAME\
      \          ${cone_mj_options:protocol}  (scale of the run, SPEC §7, §11) (default\
      \ quick)\n  prey=NAME              ${cone_mj_options:prey}  (the shipped evolved\
      \ prey, as the paper) (default evolved)\n  eval=NAME              ${cone_mj_options:eval}\
      \  (process pool, Ray actors, or MuJoCo Warp) (default local)\n  seed=N    \
      \             run seed >= 0                                                (default\
      \ 0)\n  workers=N              evaluation processes / actors; null = one per\
      \ core, 0 = in-process (default null)\n  idle_exclusion=BOOL    true: -1 per\
      \ predator per stationary iteration (Sect. 4.7); false: off;\n             \
      \            null: the protocol's choice (false in every shipped protocol) \
      \    (default null)\n  render=BOOL            at the end, draw curves.png and\
      \ film the best team on a held-out lifetime\n                         (capture.mp4,\
      \ capture.png) in the run directory; false skips them (default true)\n  resume=DIR\
      \             continue runs/<dir>; only workers=, eval=, render= (and allow_version_change=true,\n\
      \                         to continue under other mujoco/numpy versions) may\
      \ be given with it\n\nFiner settings (key=value):\n  protocol.generations=N\
      \  protocol.n_epochs=N  protocol.iterations=N  protocol.arena_side=M\n  protocol.population_scale=X\
      \ (0, 1]   method.population_size=N (null = paper size x scale)\n  protocol.approach_weight=W\
      \ [0, 1]  (beyond the paper: + W x closeness to the prey per iteration;\n  \
      \                       quick and lab 0.3, smoke and paper 0; docs/protocols.md)\n\
      \  protocol.approach_rule=kth|closest_k  (the k-th closest predator, or the\
      \ mean of the k closest;\n                         quick and lab closest_k)\
      \    protocol.physics=wheels|planar\n  +method.params.NAME=VALUE  (e.g. +method.params.bst=0.4;\
      \ docs/algorithms.md)\n  +task.options.NAME=VALUE   (e.g. +task.options.predator_speed=0.4)\
      \   prey.file=FILE.npz\n  eval.address=ADDR (eval=ray: a cluster, e.g. auto)\
      \   eval.chunks_per_worker=N\n  eval.device=cpu|cuda|cuda:N  eval.nworld=N \
      \ (eval=warp: the Warp device, worlds per batch)\n\nExamples:\n  cone-mj method=cone\
      \ task=pursuit task.team_type=2 protocol=quick seed=3\n  cone-mj -m method=cone,mesp,ccga\
      \ task.team_type=1,2 seed=0,1,2 protocol=smoke\n  cone-mj protocol=lab eval=ray\
      \ eval.address=auto\n  cone-mj protocol=paper eval=warp eval.device=cuda\n\n\
      == Configuration groups ==\n$APP_CONFIG_GROUPS\n\n== Config ==\n$CONFIG\n\n\
      Hydra's own flags: --cfg job|hydra|all, --info, -m/--multirun, --hydra-help\
      \ (hydra/launcher=joblib etc.: docs/scaling.md)."
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    root: null
    disable_existing_loggers: false
  job_logging:
    version: 1
    root: null
    disable_existing_loggers: false
  env: {}
  mode: RUN
  searchpath: []
  callbacks:
    validate_jobs:
      _target_: cone_mj.experiment.callbacks.ValidateJobs
  output_subdir: .hydra
  overrides:
    hydra:
    - hydra.run.dir=/work/campaign/h3-lab150/cone_team2_seed1
    - hydra.mode=RUN
    task:
    - protocol=lab
    - protocol.generations=150
    - method=cone
    - seed=1
    - workers=1
  job:
    name: cone_mj
    chdir: false
    override_dirname: method=cone,protocol.generations=150,protocol=lab,seed=1,workers=1
    id: ???
    num: ???
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys: []
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/main
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /work/main/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: /work/campaign/h3-lab150/cone_team2_seed1
    choices:
      eval: local
      prey: evolved
      protocol: lab
      task: pursuit
      method: cone
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: none
      hydra/hydra_logging: none
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: basic
      hydra/output: default
  verbose: false
