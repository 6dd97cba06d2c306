# @package _global_
# Jafari et al.: the reaching phase with Theorem 3.1's robust term on (K = 1). The jafari_reaching set-up
# (start 20 mm off the circle's first point along both tangential axes, z(0) = 0, so s_s(0) = 20 sigma per
# tangential axis; exact model; 5 s), the three reaching laws: fuzzy (J Table 1), sign (J eq. 30) and the
# boundary-layer saturation of J's comparator. K = 0 is jafari_reaching.yaml.
#   fsmc-lab run -m +experiment=jafari_reaching_robust
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_reaching_robust
record: false
task:
  duration: 5.0              # s
  initial_offset: [0.0, 0.02, 0.02]   # m, task frame (n1, n2, n3)
controller:
  z_initial: zero
  robust_gain: 1.0

hydra:
  sweeper:
    params:
      controller.reaching: fuzzy,sign,saturation
