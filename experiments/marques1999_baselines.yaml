# @package _global_
# M99 plane task with the practitioners' baselines (docs/controllers.md#baselines) as reference rows beside
# SMC/FSMC1/FSMC2: Raibert-Craig hybrid PI force / PD position, and Hogan impedance. Same robot, path and 30 % error.
#   fsmc-lab run -m +experiment=marques1999_baselines hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999

hydra:
  sweeper:
    params:
      controller: hybrid_pi,impedance
