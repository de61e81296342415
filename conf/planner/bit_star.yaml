# bit_star: BIT* (Gammell, Srinivasa & Barfoot 2015): batches of informed samples searched in order of their potential path length, asymptotically optimal, anytime.
# Parameters: pathbench/planners/ompl_planners.py; docs/baselines.md. Needs OMPL:
#   pip install "pathbench[ompl]"
name: bit_star
params:
  time_limit_s: 1.0           # wall-time budget of a plan (s); anytime planners use all of it
  convergence_samples: 20     # slices of the time budget after each of which an anytime planner's best length is recorded (convergence)
  samples_per_batch: 100      # samples added per batch
  rewire_factor: 1.1          # rewiring radius factor over the asymptotic-optimality bound
