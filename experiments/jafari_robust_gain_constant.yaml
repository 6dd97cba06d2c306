# @package _global_
# The control of jafari_robust_gain (same set-up): K = 0 with the reaching gain E raised by the mean of
# delta_T over the K = 1 run (10.25, 15.70, 1.31 N; 0.142, 0.214, 1.632 N m, measured with the Python law on
# this set-up and draw), so the reaching term carries on average the extra gain K delta_T gives, without
# the model-error bound that makes it vary with |M_r||r''_eq| and |G_r|.
#   fsmc-lab run -m +experiment=jafari_robust_gain_constant
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: disturbance
  - override /controller: fsmhic

experiment: jafari_robust_gain_constant
record: false
task:
  duration: 5.0              # s
uncertainty:
  scale: 0.5
  disturbance_amplitude: 10.0   # N m per joint
controller:
  reaching_gain: [30.25, 35.70, 21.31, 2.142, 2.214, 3.632]   # N (N m): E + mean delta_T of the K = 1 run

hydra:
  sweeper:
    params:
      controller.robust_gain: choice(0.0)   # single run
