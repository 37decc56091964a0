method:
  name: cone
  population_size: null
  params:
    credit: participations
    gdm: centroid
    gst_window: 5
    sst_window: 10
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
  workers: 1
  chunks_per_worker: 2
  address: null
  device: cpu
  nworld: null
seed: 4
workers: 1
idle_exclusion: null
render: true
resume: null
