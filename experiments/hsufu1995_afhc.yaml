# @package _global_
# HF95 ablations of afhc on the circle task: with/without the adaptive fuzzy term (HF95 Figs. 3-4 vs a
# PD plus stiffness adaptation), with/without gravity compensation (a variant, docs/tasks.md#circle), and whether
# the rate of the virtual desired position x_d1 includes the adaptation terms (docs/controllers.md#afhc option).
#   fsmc-lab run -m +experiment=hsufu1995_afhc hydra/launcher=joblib
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afhc

experiment: hsufu1995

hydra:
  sweeper:
    params:
      controller.fuzzy: true,false
      controller.gravity_compensation: false,true
      controller.xd_rate_includes_adaptation: true,false
