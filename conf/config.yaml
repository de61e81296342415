# pathbench's primary config: one planner on one env. A comma list (or `all`) sweeps.
#   pathbench planner=astar env=env1
#   pathbench -m planner=all env=env1,env2
defaults:
  - _self_
  - planner: astar
  - env: env1
  - runner: local
  - experiment: null
  - override hydra/launcher: joblib

seed: 0  # base seed; every trial's random streams derive from it (pathbench/seeding.py)
smooth: none  # post-process every static plan: none | bspline (section 3.5, pathbench/smoothing.py)

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${oc.select:planner.label,${planner.name}}_${env.name}
  callbacks:
    summary:
      _target_: pathbench.hydra_callbacks.SweepSummary
    progress:  # after summary: its end (the last count) comes before the summary's
      _target_: pathbench.hydra_callbacks.SweepProgress
  job:
    chdir: false
