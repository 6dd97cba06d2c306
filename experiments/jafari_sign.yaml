# @package _global_
# Jafari et al.: fsmhic with the sign reaching law -E sgn(s_s) (J eq. 30) instead of the fuzzy Table 1, same
# E; the chattering reference of the paper's "no chattering, unlike sign-based sliding mode".
#   fsmc-lab run -m +experiment=jafari_sign hydra/launcher=joblib
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari
record: false
controller:
  reaching: sign

hydra:
  sweeper:
    params:
      uncertainty: exact,mass30
