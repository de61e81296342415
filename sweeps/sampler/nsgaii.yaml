# optuna's NSGAIISampler: a genetic algorithm for two-objective studies (a Pareto front).
name: nsgaii
seed: 0
population_size: 20
