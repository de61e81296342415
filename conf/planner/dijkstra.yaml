# dijkstra: see pathbench/planners for its docstring. No hyperparameters.
name: dijkstra
params: {}
