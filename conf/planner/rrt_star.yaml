# rrt_star: RRT* (Karaman & Frazzoli 2011): RRT with rewiring, asymptotically optimal, anytime.
# Parameters: pathbench/planners/ompl_planners.py; docs/baselines.md. Needs OMPL:
#   pip install "pathbench[ompl]"
name: rrt_star
params:
  time_limit_s: 1.0           # wall-time budget of a plan (s); anytime planners use all of it
  convergence_samples: 20     # slices of the time budget after each of which an anytime planner's best length is recorded (convergence)
  range: 0.0                  # longest motion added in one step (cells); 0: OMPL's default, a fifth of the map's diagonal
  goal_bias: 0.05             # probability of sampling the goal
  rewire_factor: 1.1          # rewiring radius factor over the asymptotic-optimality bound
