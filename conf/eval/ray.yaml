# Evaluation on Ray actors (cone_mj.evaluate.pools.ray.RayEvaluationPool); results equal eval=local.
pool: ray
workers: ${workers}  # actors (one CPU each); null = one per CPU of the Ray cluster
chunks_per_worker: 2
address: null  # null: start a local Ray (num_cpus = workers); or a cluster, e.g. auto or ray://head:10001
