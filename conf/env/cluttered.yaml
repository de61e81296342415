# Randomly placed rectangles; one map per seed.
name: cluttered
kind: static
source: generator
generator: cluttered_rectangles
params: {width: 64, height: 64, n_rects: 30, max_size: 8}
n_maps: 5
first_seed: 0
select:           # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
