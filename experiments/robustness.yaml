# @package _global_
# Monte Carlo robustness: the M99 plane task over 50 seeded draws of the 30 % mass/inertia error, so
# "FSMC2 beats SMC" is shown across uncertainty, not for one draw. One run per controller, its 50 draws
# (seeds 0-49) run as one compiled batch (draws.parquet, one row per draw); recordings off.
#   fsmc-lab run -m +experiment=robustness hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999
record: false
draws: 50

hydra:
  sweeper:
    params:
      controller: smc,fsmc1,fsmc2
