# Evaluation on MuJoCo Warp (cone_mj.evaluate.pools.warp.WarpEvaluationPool): float32 physics, statistically
# equal to eval=local (SPEC §11, docs/scaling.md); needs pip install -e '.[gpu]'.
pool: warp
workers: ${workers}  # null or 0: one process drives the device (it runs the worlds in parallel)
chunks_per_worker: 2
address: null
device: cpu  # cpu (Warp's CPU device: correct, slow) | cuda | cuda:N
nworld: null  # worlds per device batch; null: 256 on cpu, 8192 on cuda
