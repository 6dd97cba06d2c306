# @package _global_
# The mechanism row of jafari_disturbance (same set-up): no reaching term (E = 0) and
# the sliding damping D = 100 diag(M_r(q0)) (711, 2487, 1134 N s/m; 19.4, 32.8, 43.4 N m s/rad for this draw's model at q0)
# raised by E/sigma, the slope of J Table 1's ZE row at s_s = 0 (20/0.02 = 1000 N s/m, 2/0.05 = 40 N m s/rad).
#   fsmc-lab run -m +experiment=jafari_disturbance_damping
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: disturbance
  - override /controller: fsmhic

experiment: jafari_disturbance_damping
record: false
task:
  duration: 5.0              # s
uncertainty:
  scale: 0.5
  disturbance_amplitude: 10.0   # N m per joint
controller:
  reaching_gain: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  sliding_damping: [1710.75, 3487.08, 2133.59, 59.41, 72.83, 83.37]   # N s/m (N m s/rad): D + E/sigma

hydra:
  sweeper:
    params:
      controller.reaching: choice(fuzzy)   # single run (E = 0: the law's choice does not matter)
