# The paper's dynamic environment 2 (section 4.2): env2's grid with many sudden discs
# appearing at seeded random places and times (from the trial's env seed, so every planner
# meets the same world in trial t). Most stand where they appear, some shuttle slowly; none
# appears where any robot could already be (pathbench/dynamic/config.py). Radii are
# inflated by the robot's radius.
name: dyn_env2
kind: dynamic
source: paper
map: env2
select:
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
dynamic:
  robot_speed: 1.0        # cells per time unit
  sensor_range: 5.0       # cells from the robot's centre to an obstacle's edge
  dt: 0.1                 # sensing period
  max_time: 300.0         # a robot not at the goal by then has failed
  f_weight: 0.5           # k of eq 9: f = k f1 + (1 - k) f2
  threat_floor: 0.05      # least distance in 1 / d^4 (eq 10)
  eval_spacing: 1.0       # travels are judged on points this far apart (eqs 9-11)
  obstacles: []
  sudden:
    count: 16             # discs per trial
    radius: [0.8, 1.3]    # drawn uniformly
    appear: [0.0, 60.0]   # appearance times, drawn uniformly (and early enough, see above)
    moving: 0.3           # share that shuttles; the rest stand
    speed: [0.1, 0.3]     # of a shuttling disc
    track: [1.0, 3.0]     # length of a shuttling disc's track, random direction
    near_path: 0.7        # share placed near the octile-optimal path (the rest anywhere)
    spread: 1.5           # their standard deviation around it (cells)
    spawn_clearance: 1.0  # extra distance from any robot that could be there, and from the goal
    threat: 1.0           # threat factor t_k (eq 10)
