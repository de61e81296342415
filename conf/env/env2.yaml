# The paper's second static environment: 40 x 40, start (0.8, 36.7), goal (32.4, 0.6).
name: env2
kind: static
source: paper
map: env2           # which of the paper's maps
select:           # which scenarios run: all | first (n) | buckets (inclusive range) | sample (n, seeded)
  mode: all
  n: 10
  buckets: [0, 1000]
  seed: 0
