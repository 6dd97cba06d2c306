# @package _global_
# HF96 moving frame under a force-sensor bias above the frame threshold: 0.5 N on world x and y (0.71 N;
# the ellipse task holds n1 and records no contact point below 0.5 N), k_e known, no noise. Out of contact
# the sensor still reads 0.71 N, so n1 = f/||f|| points along the bias instead of into the object.
# afcf (whose start dips to ~1.5 N on the defaults) against smc.
#   fsmc-lab run -m +experiment=hsufu1996_bias
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: sensor
  - override /controller: afcf

experiment: hsufu1996_bias
record: false
uncertainty:
  sensor_noise: 0.0          # N
  sensor_bias: [0.5, 0.5, 0.0]   # N, world axes

hydra:
  sweeper:
    params:
      controller: afcf,smc
