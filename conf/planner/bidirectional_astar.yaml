# bidirectional_astar: see pathbench/planners for its docstring. No hyperparameters.
name: bidirectional_astar
params: {}
