# The paper's first static environment: 32 x 32, start (5.4, 5.4), goal (28.1, 28.1).
name: env1
kind: static
source: paper
map: env1           # which of the paper's maps
select:           # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
