# @package _global_
# Jafari et al.: the reaching law where model error and disturbance matter. Every link's mass and inertia
# off by up to 50 % (uncertainty.scale = 0.5, draw 0) and a 10 N m, 1 Hz joint torque disturbance on every
# joint (J eq. 1's F(t)), default start. fsmhic with the fuzzy reaching law, the sign law, no reaching term
# (E = 0); E = 0 with the sliding damping raised to D + E/sigma (the slope of the fuzzy law's ZE row
# near s_s = 0) is jafari_disturbance_damping.yaml, smc at 2 kHz (its M99 gains exceed the ZOH limit at
# 1 kHz) jafari_disturbance_smc.yaml.
#   fsmc-lab run -m +experiment=jafari_disturbance
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: disturbance
  - override /controller: fsmhic

experiment: jafari_disturbance
record: false
task:
  duration: 5.0              # s
uncertainty:
  scale: 0.5                 # factor (1 + scale*eps) per link
  disturbance_amplitude: 10.0   # N m per joint

hydra:
  sweeper:
    params:
      controller.reaching: fuzzy,sign
      controller.reaching_gain: "[20.0,20.0,20.0,2.0,2.0,2.0],[0.0,0.0,0.0,0.0,0.0,0.0]"
