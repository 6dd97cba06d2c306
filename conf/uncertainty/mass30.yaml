# M99: link masses and inertias of the controller's model off by about 30 % (docs/uncertainty.md#mass-and-inertia).
defaults:
  - uncertainty_schema
  - _self_
name: mass30
scale: 0.3                   # factor (1 + scale*eps) per link, eps in [-1, 1]
pattern: random              # random: eps drawn from seed | fixed: eps = fixed_pattern
seed: 0
