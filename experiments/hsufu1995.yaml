# @package _global_
# Hsu & Fu 1995 (ICRA): adaptive fuzzy hybrid force/position control (afhc) on the 5-DOF arm, circle task
# with unknown stiffness (k_e = 10 000 N/m, told 5000) and a surface 5 mm off its nominal position,
# against the M99 sliding-mode baselines with implicit force control. HF95 prints no numbers (Figs. 3-4).
# The afhc ablations (no fuzzy term, gravity compensation, x_d1 rate) are hsufu1995_afhc, the tilt-table
# sampling study hsufu1995_tilt, the identifiable case hsufu1995_identifiable.
#   fsmc-lab run -m +experiment=hsufu1995 hydra/launcher=joblib
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30   # the baselines' model error; afhc uses no model terms by default
  - override /controller: afhc

experiment: hsufu1995

hydra:
  sweeper:
    params:
      controller: afhc,smc,fsmc2,hybrid_pi,impedance
