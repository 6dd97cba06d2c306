# @package _global_
# Jafari et al., ablation: fsmhic on the jafari set-up (6-DOF PUMA 560, tilted plane, 20 s at 1 kHz) with its
# reaching term switched off (E = 0: only the equivalent control and -D s_s), on the same four models as
# jafari.yaml. Which of J's claims the reaching law is needed for: a claim these runs also meet is the
# sliding surface's and the hybrid structure's, not the reaching law's.
#   fsmc-lab run -m +experiment=jafari_no_reaching hydra/launcher=joblib
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_no_reaching
record: false
controller:
  reaching_gain: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # E = 0

hydra:
  sweeper:
    params:
      uncertainty: exact,mass30,surface,stiffness
