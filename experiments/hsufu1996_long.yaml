# @package _global_
# HF96 ellipse over 7 laps (28 s): where afcf's force and position errors settle, with and without the
# fuzzy term.
#   fsmc-lab run -m +experiment=hsufu1996_long hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_long
record: false
task:
  duration: 28.0

hydra:
  sweeper:
    params:
      controller.fuzzy: true,false
