# rrt_connect: RRT-Connect (Kuffner & LaValle 2000): two trees grown towards each other; stops at the first path (not asymptotically optimal).
# Parameters: pathbench/planners/ompl_planners.py; docs/baselines.md. Needs OMPL:
#   pip install "pathbench[ompl]"
name: rrt_connect
params:
  time_limit_s: 1.0           # wall-time budget of a plan (s); anytime planners use all of it
  range: 0.0                  # longest motion added in one step (cells); 0: OMPL's default, a fifth of the map's diagonal
