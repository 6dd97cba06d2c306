# @package _global_
# M99 mechanism check: the absolute force SSE level follows the plant's joint friction, through the width
# omega_eps of the smooth Coulomb sign (docs/robots.md#joint-friction); the ordering should not depend on it.
#   fsmc-lab run -m +experiment=marques1999_friction hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999

hydra:
  sweeper:
    params:
      controller: smc,fsmc1,fsmc2
      robot.coulomb_smoothing: 0.001,0.01,0.1
