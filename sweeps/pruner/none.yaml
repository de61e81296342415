# No pruning (required for two-objective studies: optuna cannot prune them).
name: none
