# optuna's RandomSampler: independent uniform draws (a baseline for the other samplers).
name: random
seed: 0
