# @package _global_
# Jafari et al.'s comparator, "traditional SMC with boundary layer", read as the same VSMRC structure with
# the classical boundary-layer reaching term -E sat(s_s/phi) (controller.reaching=saturation) in place of the
# fuzzy Table 1, on the jafari set-up (6-DOF PUMA 560, tilted plane, 20 s at J's 1 kHz), exact model and
# +-30 % links (draw 0). phi = sigma (0.02 m/s, 0.05 rad/s, the default: the same slope E/phi at s_s = 0 as
# the fuzzy law's ZE row) and a layer four times thinner (0.005 m/s, 0.0125 rad/s). The fuzzy runs are
# jafari.yaml's; M99's implicit-force smc stays in jafari_samerate.yaml.
#   fsmc-lab run -m +experiment=jafari_saturation
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_saturation
record: false
controller:
  reaching: saturation

hydra:
  sweeper:
    params:
      controller.boundary_layer: "[0.02,0.02,0.02,0.05,0.05,0.05],[0.005,0.005,0.005,0.0125,0.0125,0.0125]"
      uncertainty: exact,mass30
