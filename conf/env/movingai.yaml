# A MovingAI benchmark map with its scenarios (published optimal lengths).
#   pathbench env=movingai env.map=PATH.map env.scen=PATH.scen env.select.mode=buckets env.select.buckets=[10,20]
# The default is a map shipped with pathbench.
name: movingai
kind: static
source: movingai
map: ${pathbench_data:movingai/random-32-32-20.map}
scen: ${pathbench_data:movingai/random-32-32-20-random-1.scen}
select:
  mode: first     # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  n: 10
  buckets: [0, 1000]
  seed: 0
