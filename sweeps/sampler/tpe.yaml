# optuna's TPESampler. constant_liar: running trials count as bad until they finish (several workers).
name: tpe
seed: 0
n_startup_trials: 10
multivariate: true
constant_liar: true
