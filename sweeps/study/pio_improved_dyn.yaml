# @package _global_
# The paper's improved PIO as the local planner of the hybrid pipeline, on a dynamic env:
# the constants the paper leaves open (R, n, the offset bound, sigma, r1, K) and T(0), mu
# and the logsig slope; population and iterations stay at the paper's 150 / 150 / 100.
# The objective is the length the robot travels (a collision or a robot that does not
# arrive counts as a failure, 3 x the static optimum).
#   pathbench-tune study=pio_improved_dyn                 # dyn_env1
#   pathbench-tune study=pio_improved_dyn env=dyn_env2
name: pio_improved_${env}
env: dyn_env1
planner:
  name: pio_improved
  params: {}
space:
  map_factor: {type: float, low: 0.01, high: 1.0, log: true}  # R of eq 12 (default 0.2)
  n_segments: {type: int, low: 4, high: 20}                   # n, Fig. 2 (default 10)
  max_offset: {type: float, low: 1.0, high: 8.0}              # offset bound, cells (default 4)
  init_sigma: {type: float, low: 0.1, high: 3.0, log: true}   # initial spread, 3.2 (default 1)
  r1: {type: float, low: 0.05, high: 1.0}                     # perturbation, eq 13 (default 0.5)
  T0: {type: float, low: 1.0, high: 1000.0, log: true}        # T(0), eq 15 (paper: 100)
  mu: {type: float, low: 0.9, high: 0.999}                    # cooling (paper: 0.99)
  boltzmann: {type: float, low: 0.1, high: 10.0, log: true}   # K of eq 15 (default 1)
  logsig_slope: {type: float, low: 1.0, high: 20.0}           # k of eq 16 (paper: 5)
