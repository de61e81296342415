# prm_star: PRM* (Karaman & Frazzoli 2011): a roadmap whose connection radius shrinks as it grows, asymptotically optimal, anytime.
# Parameters: pathbench/planners/ompl_planners.py; docs/baselines.md. Needs OMPL:
#   pip install "pathbench[ompl]"
name: prm_star
params:
  time_limit_s: 1.0           # wall-time budget of a plan (s); anytime planners use all of it
  convergence_samples: 20     # slices of the time budget after each of which an anytime planner's best length is recorded (convergence)
