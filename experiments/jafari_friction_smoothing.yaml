# @package _global_
# The mechanism run of jafari_friction's mu = 0.4 chattering: the plant's Coulomb friction on the plane is
# smoothed over v_eps (task.friction_smoothing, 1 mm/s by default), so its slope mu f_n / v_eps along the
# tangential velocity (4000 N s/m at mu = 0.4, F_d = 10 N) adds to the loop the law closes at 1 kHz. Same
# set-up as jafari_friction at mu = 0.4 with v_eps = 2 mm/s (the slope of mu = 0.2 at 1 mm/s).
#   fsmc-lab run -m +experiment=jafari_friction_smoothing
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_friction_smoothing
record: false
task:
  duration: 10.0             # s
  friction: 0.4
  friction_smoothing: 0.002  # m/s

hydra:
  sweeper:
    params:
      controller.reaching_gain: "[20.0,20.0,20.0,2.0,2.0,2.0]"
