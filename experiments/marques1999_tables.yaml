# @package _global_
# M99 FSMC2, the two reconstructions of Table 2 side by side with SMC: the default (rows M and P cross
# s_p = 0 through PS|NS, largest slope 1.5, K_d T 1.66 at 2 kHz) and the literal one (PM|NM, PB|NB: slopes
# 2.5 / 3.5, K_d T 2.76 / 3.87, above the zero-order-hold limit 2). Compare force SSE, chattering index,
# high-frequency torque RMS, period-2 share and peak torque (docs/sampling.md). Five perturbation draws.
#   fsmc-lab run -m +experiment=marques1999_tables hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999_tables
draws: 5                     # uncertainty.seed 0-4 as one batch per run (draws.parquet)

hydra:
  sweeper:
    params:
      controller: smc,fsmc2,fsmc2_literal
