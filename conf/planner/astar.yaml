# astar: see pathbench/planners for its docstring. No hyperparameters.
name: astar
params: {}
