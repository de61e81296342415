# Stop a trial whose running value after a seed is worse than the median of earlier trials there.
name: median
n_startup_trials: 5   # prune nothing until 5 trials have finished
n_warmup_steps: 2     # never prune before the third seed
