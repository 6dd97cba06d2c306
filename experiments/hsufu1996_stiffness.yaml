# @package _global_
# HF96 ellipse with a stiffness error: the controller is told k_e_hat = 5000 N/m (truth 10 000). Every
# contact point x_s = x_p - f/k_e_hat then lies f_n (1/k_e_hat - 1/k_e) = 1 mm (at 10 N) off the surface,
# outwards: the contour correction converges to that floor (docs/tasks.md#ellipse,
# docs/metrics.md#what-the-reports-check).
#   fsmc-lab run -m +experiment=hsufu1996_stiffness hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_stiffness
record: false
task:
  ke_nominal: 5000.0

hydra:
  sweeper:
    params:
      controller: afcf,smc,fsmc2
