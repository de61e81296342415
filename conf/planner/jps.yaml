# jps: see pathbench/planners for its docstring. No hyperparameters.
name: jps
params: {}
