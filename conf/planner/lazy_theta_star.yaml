# lazy_theta_star: any-angle search; see pathbench/planners/theta.py. No hyperparameters.
name: lazy_theta_star
params: {}
