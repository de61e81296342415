# astar_replan: Classical baseline: A*, and A* again around the sensed obstacles where they are now.
# Parameters: pathbench/planners/hybrid.py; docs/dynamic.md.
name: astar_replan
params:
  trigger: 0.5                # re-plan when the rest of the path is predicted to pass a known disc's edge closer than this (cells)
  block_margin: 0.25          # cells this close to a sensed obstacle's disc are blocked for the re-plan
