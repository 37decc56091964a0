method:
  name: ippo
  population_size: null
  params:
    worlds: 32
    ppo:
      n_steps: 256
      batch_size: 4096
      n_epochs: 5
      learning_rate: 0.0003
      gamma: 0.99
      gae_lambda: 0.95
      clip_range: 0.2
      ent_coef: 0.0
      vf_coef: 0.5
      max_grad_norm: 0.5
      net_arch:
      - 64
      - 64
    threads: 1
task:
  name: pursuit
  team_type: 2
  task_id: null
  options: {}
protocol:
  name: lab
  generations: 50
  n_epochs: 2
  iterations: 300
  arena_side: 0.8
  population_scale: 1.0
  idle_exclusion: false
  approach_weight: 0.3
  approach_rule: closest_k
  physics: planar
  method_params:
    init_low: -1.0
    shared_starts: true
prey:
  name: evolved
  file: null
eval:
  pool: local
  workers: null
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
seed: 0
workers: null
idle_exclusion: null
render: true
resume: null
outside:
  kind: policy
  budget: 6020000
  budget_unit: environment steps
  reference_method: cone
  reference_params: {}
