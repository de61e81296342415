# @package _global_
# A seconds-long study for tests and for trying pathbench-tune out: the paper's improved
# A* on small random maps, with a conditional parameter (min_cos only with pruning on).
#   pathbench-tune study=tiny
defaults:
  - override /pruner: none

name: tiny
planner:
  name: sync_bidir_astar
  params: {fallback: true}
space:
  direction_pruning: {type: categorical, choices: [true, false]}
  min_cos: {type: float, low: -0.5, high: 0.9, when: {direction_pruning: true}}
  retarget: {type: categorical, choices: [true, false]}
n_trials: 6
train:
  envs:
    - {from: random, name: tiny_train, params: {width: 16, height: 16, density: 0.25}, n_maps: 3}
  trials: 2
heldout:
  envs:
    - {from: random, name: tiny_heldout, params: {width: 16, height: 16, density: 0.25}, n_maps: 3,
       first_seed: 100}
  trials: 2
runner: {backend: sequential, n_jobs: 1, timeout_s: 30}
