# Rooms joined by doors; one map per seed.
name: rooms
kind: static
source: generator
generator: rooms
params: {width: 64, height: 64, room_size: 12, door_width: 2}
n_maps: 5
first_seed: 0
select:           # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
