# @package _global_
# Jafari et al.: where the reaching law could matter at the start. The tool starts 20 mm off the circle's
# first point along both tangential axes and the compensator starts from z(0) = 0 (controller.z_initial=zero),
# so s_s(0) = F1 e(0) = 0.4 m/s per tangential axis (20 x the normalization sigma) instead of 0; exact
# model. The fuzzy reaching law (J Table 1) against the sign law (J eq. 30) and against no reaching term at
# all (E = 0: only the equivalent control and -D s_s). 5 s: impact, settling and the first second of the circle.
#   fsmc-lab run -m +experiment=jafari_reaching
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_reaching
record: false
task:
  duration: 5.0              # s
  initial_offset: [0.0, 0.02, 0.02]   # m, task frame (n1, n2, n3)
controller:
  z_initial: zero

hydra:
  sweeper:
    params:
      controller.reaching: fuzzy,sign
      controller.reaching_gain: "[20.0,20.0,20.0,2.0,2.0,2.0],[0.0,0.0,0.0,0.0,0.0,0.0]"   # E; 0 = no reaching term
