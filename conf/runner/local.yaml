# How a job runs its trials (pathbench/runner.py).
trials: 10               # seeded trials per scenario (the paper: 10 runs)
n_jobs: auto             # trial workers per job; auto = cores / jobs running at once
backend: local           # local (supervised processes) | sequential (in-process, debugging) | dask
scheduler: null          # dask scheduler address, e.g. tcp://127.0.0.1:8786 (backend=dask)
timeout_s: 300           # per-trial limit in seconds (> 0; null: no limit); past it: status timeout
warmup_timeout_s: 600    # limit on a worker's warm-up (env, planner, JIT), outside timeout_s
save_paths: true         # keep each path (path_x, path_y) in trials.parquet, for figures
anyangle_reference: true # compute the exact any-angle optimum (maps up to anyangle_max_cells)
anyangle_max_cells: 16384 # larger maps get optimal_anyangle NaN, "not computed" (pathbench/optima.py)
progress: true           # progress line: the job's (single run) or the sweep's (multirun); plain lines off a terminal
timing: shared           # shared: jobs run side by side | isolated: timed jobs one at a time, 1 worker (publishable times)
memory_limit_mb: 8192    # the most resident memory (MiB) one process may hold (null: no limit):
                         #   a worker over it during a trial is ended, the trial's row has status
                         #   memory (backend=local); a job whose own process is estimated above
                         #   it (maps, records; pathbench/settings/memory.py) is refused
max_memory_gb: null      # replaced by memory_limit_mb; setting it is an error that says so
