# @package _global_
# Jafari et al., Theorem 3.1's robust term K tau_df (tau_df,i = delta_T,i tau_fs,i, our reading of J eq. 31 with
# delta_T = 0.3 |M_r||r''_eq| + 0.3 |G_r|) where model error and disturbance matter: the jafari_disturbance set-up
# (every link's mass and inertia off by up to 50 %, draw 0; a 10 N m, 1 Hz torque disturbance on every joint),
# fuzzy reaching law, K swept over 0 (our default), 0.5, 1 and 2. The same extra gain without the model bound
# (K = 0, E raised by delta_T's run mean) is jafari_robust_gain_constant.yaml.
#   fsmc-lab run -m +experiment=jafari_robust_gain
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: disturbance
  - override /controller: fsmhic

experiment: jafari_robust_gain
record: false
task:
  duration: 5.0              # s
uncertainty:
  scale: 0.5                 # factor (1 + scale*eps) per link
  disturbance_amplitude: 10.0   # N m per joint

hydra:
  sweeper:
    params:
      controller.robust_gain: 0.0,0.5,1.0,2.0
