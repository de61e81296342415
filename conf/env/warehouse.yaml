# Rows of warehouse shelves; one map per seed.
name: warehouse
kind: static
source: generator
generator: warehouse
params: {width: 80, height: 48, shelf_length: 10, shelf_width: 2, aisle_width: 3}
n_maps: 5
first_seed: 0
select:           # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
