method:
  name: cmaes
  population_size: null
  params: {}
task:
  name: pursuit
  team_type: 2
  task_id: null
  options: {}
protocol:
  name: search
  generations: 50
  n_epochs: 2
  iterations: 1000
  arena_side: 2.0
  population_scale: 1.0
  idle_exclusion: false
  approach_weight: 0.3
  approach_rule: closest_k
  physics: planar
  method_params:
    init_low: 0.0
    shared_starts: true
prey:
  name: evolved
  file: null
eval:
  pool: local
  workers: 1
  chunks_per_worker: 2
  address: null
  device: cpu
  nworld: null
logger:
  tensorboard: false
  mlflow: false
  wandb: false
  tracking_uri: null
  experiment: null
  wandb_mode: offline
seed: 1
workers: 1
idle_exclusion: null
render: true
resume: null
