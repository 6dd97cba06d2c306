# @package _global_
# The falsification control of the jafari_disturbance_smc row: fsmhic with its reaching term off (E = 0) in
# the same set-up (±50 % links, 10 N m joint disturbance, 2 kHz).
#   fsmc-lab run -m +experiment=jafari_disturbance_smc_no_reaching
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: disturbance
  - override /controller: fsmhic

experiment: jafari_disturbance_smc_no_reaching
record: false
task:
  duration: 5.0              # s
  dt: 0.0005                 # s, RK4 step
  control_period: 0.0005     # s, 2 kHz
uncertainty:
  scale: 0.5
  disturbance_amplitude: 10.0   # N m per joint
controller:
  reaching_gain: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # E = 0

hydra:
  sweeper:
    params:
      controller: choice(fsmhic)   # single run
