# A perfect maze with corridors of the given width; one map per seed.
name: maze
kind: static
source: generator
generator: maze
params: {width: 63, height: 63, corridor_width: 2}
n_maps: 5
first_seed: 0
select:           # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
