# @package _global_
# HF95 afhc with and without the sampling bound on the learned slopes df_s/ds of the fuzzy tables
# (controller.slope_bound: coupled = our default, axis = per-axis bound, none = HF95's update). Unbounded, the learned tilt
# slopes take the loop figure T max Re eig(H^-1 (K + slopes)) past the zero-order-hold limit 2 in lap 2
# and the torque chatters at 1 kHz; bounded, it stays below 0.8 x 2 (docs/sampling.md). Compare force and
# tangential RMS per period with chattering index, HF torque RMS, period-2 share and zoh_figure_max.
#   fsmc-lab run -m +experiment=hsufu1995_slope_bound
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afhc

experiment: hsufu1995
record: false

hydra:
  sweeper:
    params:
      controller.slope_bound: coupled,axis,none
