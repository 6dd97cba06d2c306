# @package _global_
# Marques & Sá da Costa 1999 at a joint-friction width closer to the exact Coulomb sign: omega_eps = 0.001 rad/s
# in tanh(qd/omega_eps) instead of our default 0.01 (docs/robots.md#joint-friction). The width sets the absolute
# level of the force SSE; this is the reading nearer a plant with plain Coulomb friction. Same plant, task and
# five draws as marques1999.yaml otherwise.
#   fsmc-lab run -m +experiment=marques1999_narrow_friction hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999_narrow_friction
draws: 5                     # uncertainty.seed 0-4 as one batch per run (draws.parquet)
robot:
  coulomb_smoothing: 0.001

hydra:
  sweeper:
    params:
      controller: smc,fsmc1,fsmc2
