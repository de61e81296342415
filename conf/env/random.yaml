# Uniform random obstacles (pathbench/maps/generators.py); one map per seed.
name: random
kind: static
source: generator
generator: uniform_random
params: {width: 64, height: 64, density: 0.2}
n_maps: 5
first_seed: 0
select:           # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
