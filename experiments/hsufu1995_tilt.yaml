# @package _global_
# HF95 afhc: the tilt-axis fuzzy tables and the sampling limit. The learned slope of f_s in s on a tilt
# axis adds to K; the tilt modes of the 5-DOF arm have small task-space inertia, so the slope reaches the
# zero-order-hold limit and the torque chatters at the Nyquist frequency in bursts. Sweep the tilt
# adaptation gain (200 = the default of docs/controllers.md#afhc, 0 = no tilt learning) and the tilt s universe (wider
# cells, smaller slope for the same learned values).
#   fsmc-lab run -m +experiment=hsufu1995_tilt hydra/launcher=joblib
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afhc

experiment: hsufu1995
controller:
  slope_bound: none          # the mechanism this sweep studies needs HF95's unbounded update

hydra:
  sweeper:
    params:
      controller.rotation.gamma: 0.0,50.0,200.0
      controller.rotation.s_universe: "[-0.5,0.5],[-2.0,2.0]"
