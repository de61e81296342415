# @package _global_
# The paper's dynamic comparison (Sun & Wang 2021, section 4.2, Tables 3-4): traditional PIO
# against the improved PIO as the local stage of the same pipeline (global aco_improved,
# B-spline, re-planning between P and M), on dyn_env1 and dyn_env2, 10 seeded trials each;
# with the paper's whole method under its own name (hybrid), the classical re-planning
# baseline (astar_replan) and a static planner that never re-plans (astar), whose
# collisions show. Every planner is judged on the path it travelled (docs/dynamic.md).
#   pathbench -m experiment=paper_dynamic
# Paper settings (N_pmax = 150, N_cmax1 = 150, N_cmax2 = 100, T(0) = 100, mu = 0.99,
# logsig slope 5) are the planners' defaults (conf/planner/pio*.yaml).
runner:
  trials: 10

hydra:
  sweeper:
    params:
      planner: pio,pio_improved,hybrid,astar_replan,astar
      env: dyn_env1,dyn_env2
