# Evaluation on this machine: a process pool (cone_mj.evaluate.pools.local.EvaluationPool).
pool: local
workers: ${workers}  # processes; null = one per core, 0 = in the main process
chunks_per_worker: 2
address: null
