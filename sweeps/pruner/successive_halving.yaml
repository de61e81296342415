# Asynchronous successive halving: keep the best 1/reduction_factor of trials at each rung.
name: successive_halving
min_resource: 2
reduction_factor: 3
