# theta_star: any-angle search; see pathbench/planners/theta.py. No hyperparameters.
name: theta_star
params: {}
