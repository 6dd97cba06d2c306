# @package _global_
# Jafari et al. against boundary-layer SMC at the same control rate: fsmhic (fuzzy reaching law) and smc
# (M99's gains, task-space boundary layer) both at 2 kHz with RK4 at 0.5 ms and the exact model. At J's
# 1 kHz smc's K_d T = 2.2 exceeds the zero-order-hold limit 2, so a 1 kHz comparison measures a sampling
# artefact of smc's gains, not the boundary layer. fsmhic without the friction force in e_f on the position
# axes (controller.tangential_force_error=false) is in jafari_samerate_friction.yaml. 5 s (impact and the
# first second of the circle).
#   fsmc-lab run -m +experiment=jafari_samerate
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_samerate
record: false
task:
  duration: 5.0              # s
  dt: 0.0005                 # s, RK4 step
  control_period: 0.0005     # s, 2 kHz

hydra:
  sweeper:
    params:
      controller: fsmhic,smc
