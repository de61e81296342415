# A fast look: 3 trials per scenario.
defaults:
  - local
  - _self_
trials: 3
