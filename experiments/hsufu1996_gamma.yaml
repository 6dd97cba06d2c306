# @package _global_
# HF96 afcf across the fuzzy adaptation gain gamma (HF96 prints none; ours defaults to 2e4 N/(m/s) per s):
# a small gamma keeps lap 1 PD-like but learns too little by lap 3, a large one learns in lap 1 already.
# Values fixed before the run: a decade around the default, log-spaced.
#   fsmc-lab run -m +experiment=hsufu1996_gamma hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_gamma
record: false

hydra:
  sweeper:
    params:
      controller.gamma: "[2000.0,2000.0,2000.0],[7000.0,7000.0,7000.0],[20000.0,20000.0,20000.0],[70000.0,70000.0,70000.0]"
