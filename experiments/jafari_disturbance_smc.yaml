# @package _global_
# Boundary-layer smc (M99's gains) in the jafari_disturbance set-up, at 2 kHz with RK4
# at 0.5 ms: at J's 1 kHz its K_d T = 2.2 exceeds the zero-order-hold limit 2 and it chatters at the Nyquist
# frequency, a sampling artefact rather than a property of the boundary layer. fsmhic at the same 2 kHz for
# the pairing.
#   fsmc-lab run -m +experiment=jafari_disturbance_smc
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: disturbance
  - override /controller: fsmhic

experiment: jafari_disturbance_smc
record: false
task:
  duration: 5.0              # s
  dt: 0.0005                 # s, RK4 step
  control_period: 0.0005     # s, 2 kHz for both controllers
uncertainty:
  scale: 0.5
  disturbance_amplitude: 10.0   # N m per joint

hydra:
  sweeper:
    params:
      controller: fsmhic,smc
