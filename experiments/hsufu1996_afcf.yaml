# @package _global_
# afcf ablations on the HF96 ellipse: with/without the adaptive fuzzy term, with/without gravity
# compensation (HF96 uses no model terms: gravity then pulls the tool off the wall at 0.14 s), and the tilt
# s universe (0.5 rad/s, afhc's, lets the learned tilt slope reach the zero-order-hold limit).
#   fsmc-lab run -m +experiment=hsufu1996_afcf hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_afcf
record: false

hydra:
  sweeper:
    params:
      controller.fuzzy: true,false
      controller.gravity_compensation: true,false
      controller.rotation.s_universe: "[-2.0,2.0],[-0.5,0.5]"
