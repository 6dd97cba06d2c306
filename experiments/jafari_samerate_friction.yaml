# @package _global_
# fsmhic of jafari_samerate (same set-up) with e_f zeroed on the position axes
# (controller.tangential_force_error=false): J eq. (17) puts the whole measured force, friction included,
# into e_f, and on the position axes the objective impedance K_d e = -e_f then holds the tool mu F_d / K_d
# = 0.5 mm behind the circle.
#   fsmc-lab run -m +experiment=jafari_samerate_friction
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_samerate_friction
record: false
task:
  duration: 5.0              # s
  dt: 0.0005                 # s, RK4 step
  control_period: 0.0005     # s, 2 kHz

hydra:
  sweeper:
    params:
      controller.tangential_force_error: choice(false)
