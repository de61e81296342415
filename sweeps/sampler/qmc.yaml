# optuna's QMCSampler: a scrambled Sobol sequence, spreading trials evenly over the space.
name: qmc
seed: 0
qmc_type: sobol
