# @package _global_
# HF96 afcf with and without the sampling bound on the learned slopes df_s/ds of the fuzzy tables
# (controller.slope_bound: axis = our default, coupled = the coupled bound, none = HF96's update). Unbounded, the learned tilt
# slope passes the zero-order-hold limit in lap 3 (t = 8.1 s) and the torque chatters at 1 kHz; bounded,
# the loop figure stays below 0.8 x 2 at some cost in lap-3 force RMS (docs/sampling.md).
#   fsmc-lab run -m +experiment=hsufu1996_slope_bound
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_slope_bound
record: false

hydra:
  sweeper:
    params:
      controller.slope_bound: coupled,axis,none
