# @package _global_
# J's comparator (VSMRC with the boundary-layer reaching term -E sat(s_s/phi), phi = sigma) in the
# jafari_disturbance set-up (+-50 % links, draw 0; 10 N m, 1 Hz joint disturbance; 1 kHz; 5 s), K = 0 and
# K = 1 (Theorem 3.1's robust term), beside the fuzzy runs of jafari_disturbance and jafari_robust_gain.
#   fsmc-lab run -m +experiment=jafari_disturbance_saturation
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: disturbance
  - override /controller: fsmhic

experiment: jafari_disturbance_saturation
record: false
task:
  duration: 5.0              # s
uncertainty:
  scale: 0.5
  disturbance_amplitude: 10.0   # N m per joint
controller:
  reaching: saturation

hydra:
  sweeper:
    params:
      controller.robust_gain: 0.0,1.0
