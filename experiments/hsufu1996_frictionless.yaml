# @package _global_
# HF96 ellipse over 7 laps on a plant without joint friction (robot.friction=false), afcf with and without
# the fuzzy term: HF96's analysis neglects the friction forces; hsufu1996_long is the same on the PUMA plant.
#   fsmc-lab run -m +experiment=hsufu1996_frictionless hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_frictionless
record: false
robot:
  friction: false
task:
  duration: 28.0

hydra:
  sweeper:
    params:
      controller.fuzzy: true,false
