# @package _global_
# The falsification control of the jafari_samerate rows: fsmhic with its reaching term off (E = 0), same
# 2 kHz set-up, with and without the friction force in e_f on the position axes (jafari_samerate,
# jafari_samerate_friction).
#   fsmc-lab run -m +experiment=jafari_samerate_no_reaching
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_samerate_no_reaching
record: false
task:
  duration: 5.0              # s
  dt: 0.0005                 # s, RK4 step
  control_period: 0.0005     # s, 2 kHz
controller:
  reaching_gain: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # E = 0

hydra:
  sweeper:
    params:
      controller.tangential_force_error: true,false
