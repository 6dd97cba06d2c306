# @package _global_
# HF95 identifiability (docs/controllers.md#afhc): k_e_hat converges to k_e only if the regressor [x_c1, -1] varies.
# With x_c1 measured from the true surface (zero offset) it varies by 100 % during the f_d ramp; with the
# paper's 5 mm offset only by ~20 %, and only the combination k_e_hat x_c1 - xi_hat converges.
# Faster stiffness adaptation, slower surface adaptation (gamma_1 = 1e8, gamma_2 = 2), as in docs/controllers.md#afhc.
#   fsmc-lab run -m +experiment=hsufu1995_identifiable hydra/launcher=joblib
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afhc

experiment: hsufu1995

task:
  surface_offset: 0.0        # m: the nominal surface is the true one
controller:
  gamma_ke: 1.0e8
  gamma_xi: 2.0

hydra:
  sweeper:
    params:
      controller.fuzzy: true,false
