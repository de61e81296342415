# sync_bidir_astar: the paper's improved A* (Sun & Wang 2021, 2.1-2.2); see pathbench/planners/sync_bidir.py.
name: sync_bidir_astar
params:
  direction_pruning: true  # drop children with D(n) = cos(theta) < min_cos (eqs 2-4)
  min_cos: 0.0             # pruning threshold; the paper uses 0
  fallback: true           # run plain A* when the pruned searches fail to meet
  retarget: true           # re-evaluate OPEN against the moving target at every step
