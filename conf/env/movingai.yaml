# A MovingAI benchmark map with its scenarios (published optimal lengths).
#   pathbench env=movingai env.map=PATH.map env.scen=PATH.scen env.select.mode=buckets env.select.buckets=[10,20]
# A suite: every X.map of folders or globs with its X.map.scen, one row per map (replaces map and scen).
#   pathbench env=movingai env.suite=DIR      env.suite='DIR/*.map'      env.suite=[a.map,b.map]
# Bare names (den520d.map, or a pattern such as 'room-*.map') are the maps shipped with
# pathbench when no such file exists: `pathbench data list`. The default is one of them.
name: movingai
kind: static
source: movingai
map: ${pathbench_data:movingai/random-32-32-20.map}
scen: ${pathbench_data:movingai/random-32-32-20.map.scen}
suite: null       # folder, glob, .map file, or a list of them; when set, map and scen are not used
select:           # applies to each map
  mode: first     # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  n: 10
  buckets: [0, 1000]
  seed: 0
