# dstar_lite: D* Lite (Koenig & Likhachev 2002): astar_replan's re-plans as repairs of one backward search.
# Parameters: pathbench/planners/incremental.py; docs/baselines.md.
name: dstar_lite
params:
  trigger: 0.5                # re-plan when the rest of the path is predicted to pass a known disc's edge closer than this (cells)
  block_margin: 0.25          # cells this close to a sensed obstacle's disc are blocked for the re-plan
