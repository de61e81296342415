# Hyperband: several successive-halving brackets over the seeds.
name: hyperband
min_resource: 2
reduction_factor: 3
